"""Registers every subcommand module with the ``icarus`` group (one import per command)."""
from . import check  # noqa: F401
from . import view  # noqa: F401
from . import repl  # noqa: F401
from . import run  # noqa: F401
from . import catalog  # noqa: F401
from . import worlds  # noqa: F401
from . import sweep  # noqa: F401
from . import schema  # noqa: F401
