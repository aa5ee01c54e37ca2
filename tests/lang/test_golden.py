"""Rendered output of `tests/lang/golden/sample.icr` against golden files, one per format.

The golden files were checked by hand, line by line, against the sample program: the carets
sit under `(onn ?z ?b)`, `?value` (after a tab, expanded to 4 columns) and `0`; the help lines
are the ones the analyzer documents; the JSON positions match the text positions. Regenerate
only after checking the new output the same way.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from icarus.lang.loader import check_file
from icarus.lang.render import render_all_concise, render_all_text, render_json

GOLDEN = Path(__file__).parent / "golden"
SAMPLE = "tests/lang/golden/sample.icr"  # relative, so the rendered paths do not depend on the checkout


@pytest.fixture
def result(monkeypatch):
    monkeypatch.chdir(GOLDEN.parents[2])
    return check_file(SAMPLE)


def test_text(result) -> None:
    out = render_all_text(list(result.diagnostics), {SAMPLE: result.source}, 1)
    assert out == (GOLDEN / "sample.txt").read_text(encoding="utf-8")


def test_concise(result) -> None:
    assert render_all_concise(list(result.diagnostics), 1) == (GOLDEN / "sample.concise.txt").read_text(encoding="utf-8")


def test_json(result) -> None:
    out = render_json(list(result.diagnostics), [SAMPLE], failed=True)
    assert out == (GOLDEN / "sample.json").read_text(encoding="utf-8")
