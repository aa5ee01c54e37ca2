"""Registers every subcommand module with the ``icarus`` group (one import per command)."""
