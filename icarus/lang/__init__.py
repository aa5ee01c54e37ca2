"""The ICARUS language front end: reading, lowering to the IR, and analysis.

This package knows nothing of the runtime or the simulator.
"""

from .diagnostics import Diagnostic
from .ir import Program
from .loader import CheckResult, check_file, check_source, check_text, parse_source, read_source
from .source import Source, Span

__all__ = ["CheckResult", "Diagnostic", "Program", "Source", "Span", "check_file", "check_source", "check_text",
           "parse_source", "read_source"]
