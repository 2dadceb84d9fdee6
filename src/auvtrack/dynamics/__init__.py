"""The dynamic half of the cascade: Fossen's plant, computed torque, thrust allocation."""
