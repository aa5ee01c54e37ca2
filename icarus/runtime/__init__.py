"""The ICARUS runtime: inference, goal management and teleoreactive execution over the IR."""
