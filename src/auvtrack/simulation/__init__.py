"""Simulation: the blocks' protocols, the closed loops, the integration driver, the compiled statements."""
