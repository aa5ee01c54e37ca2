"""Diagnostics for CI and editors: GitHub Actions workflow commands and SARIF 2.1.0.

Contract: pure functions from diagnostics to strings, like :mod:`icarus.lang.render`; nothing
here prints. :func:`render_github` gives one ``::error``/``::warning`` line per diagnostic (file,
line, column and end, the code as the title), then the summary. :func:`render_sarif` gives one
SARIF 2.1.0 log with one run: the tool's rules are the codes that occur (with their titles from
:data:`icarus.lang.codes.CODES`), each result a diagnostic with its region (1-based lines and
columns, counted in Unicode code points) and its help lines in the message.
"""

from __future__ import annotations

import json
from pathlib import Path
from urllib.parse import quote

from .codes import CODES
from .diagnostics import Diagnostic
from .render import summary

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def github_line(diagnostic: Diagnostic) -> str:
    """``::error file=a.icr,line=3,col=5,endLine=3,endColumn=9,title=E0301::message``."""
    props = [f"file={_escape_property(diagnostic.path)}"]
    span = diagnostic.span
    if span is not None:
        props += [f"line={span.line}", f"col={span.col}", f"endLine={span.end_line}", f"endColumn={span.end_col}"]
    props.append(f"title={_escape_property(diagnostic.code + ': ' + CODES.get(diagnostic.code, ('', ''))[1])}")
    message = diagnostic.message + "".join(f"\nhelp: {h}" for h in diagnostic.helps)
    return f"::{diagnostic.severity} {','.join(props)}::{_escape_data(message)}"


def render_github(diagnostics: list[Diagnostic], files: int) -> str:
    return "".join(github_line(d) + "\n" for d in diagnostics) + summary(diagnostics, files) + "\n"


def _uri(path: str) -> str:
    p = Path(path)
    return p.as_uri() if p.is_absolute() else quote(p.as_posix())


def render_sarif(diagnostics: list[Diagnostic], version: str, failed: bool) -> str:
    codes = sorted({d.code for d in diagnostics})
    index = {code: i for i, code in enumerate(codes)}
    rules = [{"id": code, "name": code,
              "shortDescription": {"text": CODES[code][1] if code in CODES else code},
              "defaultConfiguration": {"level": CODES[code][0] if code in CODES else "error"},
              "help": {"text": f"icarus explain {code}"}} for code in codes]
    results = []
    for d in diagnostics:
        location = {"physicalLocation": {"artifactLocation": {"uri": _uri(d.path)}}}
        if d.span is not None:
            location["physicalLocation"]["region"] = {"startLine": d.span.line, "startColumn": d.span.col,
                                                      "endLine": d.span.end_line, "endColumn": d.span.end_col}
        text = d.message + "".join(f"\nhelp: {h}" for h in d.helps) + "".join(f"\nnote: {n}" for n in d.notes)
        results.append({"ruleId": d.code, "ruleIndex": index[d.code], "level": d.severity,
                        "message": {"text": text}, "locations": [location]})
    log = {"$schema": SARIF_SCHEMA, "version": "2.1.0",
           "runs": [{"tool": {"driver": {"name": "icarus", "version": version, "rules": rules}},
                     "columnKind": "unicodeCodePoints",
                     "invocations": [{"executionSuccessful": True, "exitCode": 1 if failed else 0}],
                     "results": results}]}
    return json.dumps(log, indent=2, ensure_ascii=False) + "\n"
