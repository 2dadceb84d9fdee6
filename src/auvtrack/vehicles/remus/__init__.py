"""remus."""
