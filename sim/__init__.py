"""The built-in urban driving simulator (knows nothing of ICARUS beyond the environment protocol)."""
