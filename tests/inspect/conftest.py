import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from tracebuilder import write_trace  # noqa: E402


@pytest.fixture
def trace_file(tmp_path: Path) -> Path:
    return write_trace(tmp_path / "run.jsonl")


@pytest.fixture(scope="session")
def blocks_trace(tmp_path_factory) -> Path:
    """A real trace of a run outside the city: `icarus run` in the Blocks World with the problem
    solver on the Sussman anomaly (c on a, b alone), beliefs recorded (tests/inspect/test_non_city.py)."""
    from click.testing import CliRunner

    from icarus.cli import cli
    program = Path(__file__).resolve().parents[1] / "solver" / "programs" / "blocksworld-ops.icr"
    path = tmp_path_factory.mktemp("blocks") / "sussman.jsonl"
    result = CliRunner().invoke(cli, ["run", str(program), "--world", "blocksworld:towers=a,c/b", "--problem",
                                      "((on a b) (on b c))", "--trace-json", str(path), "--trace-beliefs", "-q"])
    assert result.exit_code == 0, result.output
    return path
