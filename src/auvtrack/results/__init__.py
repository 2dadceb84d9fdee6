"""The result of a run: named signals, metrics, its tables, the run folder, reading it back."""
