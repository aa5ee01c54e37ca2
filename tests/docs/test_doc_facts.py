"""Facts the docs state, checked against the files and the program (issue 14: docs that match).

Each test compares a doc with what it describes, computing the expected value from the files at
test time, so a legitimate change to a program or a command fails here only when its doc was
left behind.
"""

from __future__ import annotations

import json
import re
import sys
import tomllib
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from quotes import blocks, problem, quotes  # noqa: E402

import icarus  # noqa: E402
from icarus.cli import cli  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DOCS = sorted((REPO / "docs").rglob("*.md")) + [REPO / "README.md"]


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(REPO)))
def test_quoted_program_text_is_in_its_file(doc: Path) -> None:
    for quote in quotes(doc):
        assert problem(quote) is None, f"{doc.name}:{quote.line}: {problem(quote)}"


def test_the_tutorial_quotes_its_program_and_scenario() -> None:
    tutorial = REPO / "docs" / "tutorial.md"
    marked = {q.line for q in quotes(tutorial)}
    # every lisp and toml block of the tutorial is a checked quotation, not a copy made by hand
    unmarked = [line for line, language, _, _ in blocks(tutorial) if language in ("lisp", "toml") and line not in marked]
    assert not unmarked, f"docs/tutorial.md: blocks at lines {unmarked} have no <!-- quoted from ... --> marker"
    assert any(q.kind == "all of" and q.path == "sim/scenarios/cruiser.toml" for q in quotes(tutorial))


def test_the_lane_keeping_snippet_has_the_wheel_lag_term() -> None:
    # the instance: the quoted *steer must be the program's, which allows for the wheel's lag
    text = (REPO / "docs" / "tutorial.md").read_text(encoding="utf-8")
    assert "3888" in text and "((centered-in-lane ?self ?_l1 ?_l2)" in text


def test_path_examples_cite_the_lines_of_their_clauses() -> None:
    doc = REPO / "docs" / "trace.md"
    checked = 0
    for line, language, text, before in blocks(doc):
        marker = next((re.search(r"<!-- a path of (\S+) -->", b) for b in before if "a path of" in b), None)
        if not marker:
            continue
        program = icarus.load(REPO / marker[1])
        path = json.loads(text)
        assert path["lines"] == [program.skills[c].span.line for c in path["clauses"]], f"trace.md:{line}"
        heads = [re.match(r"\(([^\s()]+)", s)[1] for s in path["skills"]]
        assert heads == [str(program.skills[c].head.pred) for c in path["clauses"]], f"trace.md:{line}"
        checked += 1
    assert checked >= 1


def _case(page: str) -> tuple[Path, str, str | None]:
    """The case file a diagnostic page's Example names, its lisp block and its `reports` block."""
    example = page[page.index("## Example"):page.index("## Fix")] if "## Example" in page else ""
    cited = re.search(r"`(tests/lang/cases/[^`]+\.icr)`", example)
    lisp = re.search(r"```lisp\n(.*?)```", example, re.S)
    report = re.search(r"reports\s*\n\s*```\n(.*?)```", example, re.S)
    return (REPO / cited[1] if cited else None), (lisp[1] if lisp else None), (report[1] if report else None)


PAGES = sorted((REPO / "docs" / "diagnostics").glob("[EW][0-9]*.md"))


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.stem)
def test_diagnostic_pages_show_their_case_file_and_what_check_reports(page: Path) -> None:
    from icarus.cli.programs import ENVIRONMENTS
    from icarus.lang.loader import check_file
    from icarus.lang.render import header
    case, lisp, report = _case(page.read_text(encoding="utf-8"))
    if case is None:
        pytest.skip(f"{page.name} shows no case file (a file-level problem such as an unreadable file)")
    data = case.read_text(encoding="utf-8", errors="replace")
    if lisp is not None and " ... " not in lisp:                 # " ... " marks an abridged example
        # the snippet is the case file without its `;! CODE L:C` expectation lines, so the line
        # numbers the report shows are the snippet's
        kept = "".join(line for line in data.splitlines(True) if not re.match(r";!\s*[EW]\d{4}", line))
        assert lisp == kept, f"{page.name}: the example is not {case.name} as it is"
    if report is not None:
        env = re.search(r";!\s*env\s+(\S+)", data)
        result = check_file(str(case.relative_to(REPO)), ENVIRONMENTS[env[1]] if env else None, ENVIRONMENTS)
        headers = {header(d) for d in result.diagnostics}
        for line in report.strip().splitlines():
            if re.match(r"tests/lang/cases/\S+: (error|warning)\[", line):
                assert line in headers, f"{page.name}: `icarus check` does not report {line}"


def test_every_markdown_file_the_docs_name_exists() -> None:
    named = re.compile(r"\(([\w./-]+\.md)(?:#[\w-]*)?\)|`((?:docs/)?[\w/-]+\.md)`")
    for doc in DOCS:
        for m in named.finditer(doc.read_text(encoding="utf-8")):
            target = m[1] or m[2]
            if re.search(r"\b[A-Z]{3,}\.md$", target):   # a placeholder such as CODE.md
                continue
            candidates = [doc.parent / target, REPO / target, REPO / "docs" / target]
            assert any(c.is_file() for c in candidates), f"{doc.relative_to(REPO)} names {target}, which does not exist"


CODE = [p for top in ("icarus", "sim", "tests", "benchmarks", "programs") for p in sorted((REPO / top).rglob("*"))
        if p.suffix in (".py", ".icr", ".toml", ".js", ".html") and p != Path(__file__).resolve()]


def test_docstrings_and_comments_cite_docs_that_exist() -> None:
    # issue 14: code cited a `semantics.md` the repository does not have; the rules it cited are
    # in docs/language.md and docs/architecture.md. Every docs/ page the code names must exist.
    for path in CODE:
        text = path.read_text(encoding="utf-8", errors="replace")
        where = path.relative_to(REPO)
        assert "semantics.md" not in text and "semantics §" not in text, f"{where} cites semantics.md"
        for m in re.finditer(r"\bdocs/[\w/-]+\.md\b", text):
            if not re.search(r"\b[A-Z]{3,}\.md$", m[0]):
                assert (REPO / m[0]).is_file(), f"{where} names {m[0]}, which does not exist"


def test_the_complete_example_of_the_language_achieves_its_goals() -> None:
    from icarus.worlds import open_world
    text = (REPO / "docs" / "language.md").read_text(encoding="utf-8")
    example = re.search(r"A complete example: `([^`]+)`", text)[1]
    agent = icarus.Agent(icarus.load(REPO / example), open_world("blocks"))
    for _ in range(40):
        agent.step()
    assert agent.goals and all(goal.satisfied for goal in agent.goals)


def test_the_readme_names_the_distribution_and_the_optional_watching_step() -> None:
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    name = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]["name"]
    assert f"**`{name}`**" in readme
    assert "icarus view" in readme and "icarus repl" in readme and "--trace-json" in readme


# Which doc describes each command's options: cli.md, and the pages it links for the details.
OPTION_DOCS = {"repl": ["cli.md", "repl.md"], "view": ["cli.md", "viewing.md"], "plot": ["cli.md", "viewing.md"],
               "render": ["cli.md", "viewing.md"]}


@pytest.mark.parametrize("command", sorted(cli.commands))
def test_every_option_of_every_command_is_documented(command: str) -> None:
    text = "".join((REPO / "docs" / name).read_text(encoding="utf-8") for name in OPTION_DOCS.get(command, ["cli.md"]))
    assert f"icarus {command}" in text, f"docs/cli.md does not describe `icarus {command}`"
    for param in cli.commands[command].params:
        flags = [f for f in getattr(param, "opts", []) if f.startswith("-")]
        if flags and "--help" not in flags:
            # a flag counts as documented under its long or its short name
            assert any(re.search(re.escape(f) + r"(?![\w-])", text) for f in flags), \
                f"`icarus {command} {flags[0]}` is not in the docs"


def test_the_run_synopsis_lists_every_option_of_run() -> None:
    cli_md = (REPO / "docs" / "cli.md").read_text(encoding="utf-8")
    synopsis = re.search(r"## `icarus run PROGRAM`\s*\n\s*\n((?:    .*\n)+)", cli_md)[1]
    for param in cli.commands["run"].params:
        long_flags = [f for f in getattr(param, "opts", []) if f.startswith("--")]
        if long_flags and long_flags[0] != "--help":
            short = [f for f in param.opts if not f.startswith("--")]
            assert any(f in synopsis for f in long_flags + short), f"the synopsis of `icarus run` lacks {long_flags[0]}"


SHIPPED = [REPO / "README.md"] + [p for top in ("icarus", "docs", "programs") for p in sorted((REPO / top).rglob("*"))
                                  if p.is_file() and "__pycache__" not in p.parts]
OUTSIDE = ("../shared", "/work/", "shared/design", "problem-solving.md")
"""What points outside the repository: the project's private design notes and its working directories,
which users do not have (docs/solving.md and docs/learning.md cite the published papers instead)."""


def test_no_shipped_file_points_outside_the_repository() -> None:
    assert len(SHIPPED) > 100 and REPO / "docs" / "solving.md" in SHIPPED   # the walk found the tree
    for path in SHIPPED:
        text = path.read_bytes().decode("utf-8", errors="replace")
        for needle in OUTSIDE:
            assert needle not in text, f"{path.relative_to(REPO)} refers to {needle!r}, which users do not have"
