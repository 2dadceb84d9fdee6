"""Fossen's depth and heading autopilots, their setpoint stage and the metrics of a manoeuvre."""
