"""Self-checking case files: each `tests/lang/cases/*.icr` states the diagnostics it must produce.

Convention (docs/diagnostics/README.md): a comment line `;! CODE LINE:COL` expects a diagnostic
with that code at that position (`;! CODE -` for one with no position, such as a file that is not
UTF-8); `;! env NAME` checks the file against that environment's vocabulary. The set of
(code, line, col) found must equal the set expected: nothing missing, nothing extra. The expected
positions were counted by hand from the case text.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from icarus.cli.programs import ENVIRONMENTS
from icarus.lang.codes import CODES
from icarus.lang.loader import check_file

CASES = Path(__file__).parent / "cases"
EXPECT = re.compile(rb";!\s*([EW]\d{4})\s+(?:(\d+):(\d+)|-)")
ENV = re.compile(rb";!\s*env\s+(\S+)")


def expected(path: Path) -> set[tuple[str, int | None, int | None]]:
    data = path.read_bytes()
    return {(m[1].decode(), int(m[2]) if m[2] else None, int(m[3]) if m[3] else None) for m in EXPECT.finditer(data)}


def found(path: Path) -> set[tuple[str, int | None, int | None]]:
    env = ENV.search(path.read_bytes())
    vocabulary = ENVIRONMENTS[env[1].decode()] if env else None
    result = check_file(path, vocabulary, ENVIRONMENTS)
    return {(d.code, d.span.line if d.span else None, d.span.col if d.span else None) for d in result.diagnostics}


@pytest.mark.parametrize("path", sorted(CASES.glob("*.icr")), ids=lambda p: p.stem)
def test_case_file(path: Path) -> None:
    want = expected(path)
    assert want, f"{path.name} states no expectation"
    assert found(path) == want


def test_case_names_start_with_a_code_they_expect() -> None:
    for path in CASES.glob("*.icr"):
        code = path.stem.split("_")[0]
        assert code in {c for c, _, _ in expected(path)}, path.name


def test_every_code_has_a_case_or_a_dedicated_test() -> None:
    # E0001 (unreadable file) is covered by tests/cli/test_check_cli.py, E0003 (huge file) by test_files.py.
    covered = {p.stem.split("_")[0] for p in CASES.glob("*.icr")} | {"E0001", "E0003"}
    assert set(CODES) <= covered, sorted(set(CODES) - covered)


def test_every_code_has_an_explain_page() -> None:
    pages = Path(__file__).parents[2] / "docs" / "diagnostics"
    for code, (_, title) in CODES.items():
        page = (pages / f"{code}.md").read_text(encoding="utf-8")
        assert page.startswith(f"# {code}: {title}\n") and "## Example" in page and "## Fix" in page, code
