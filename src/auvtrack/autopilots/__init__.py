"""autopilots."""
