"""The water: sea currents in inertial axes, with their rates."""
