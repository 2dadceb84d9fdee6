"""Reading and validating scenarios: documents, tables, the kinematic and setpoint scenarios, the built-ins."""
