"""What ``auvtrack check`` reports before a run: references a vehicle cannot follow, the thrust they need."""
