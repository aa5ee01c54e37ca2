"""The REPL transcripts of docs/repl.md reproduce: each `<!-- transcript NAME -->` block is replayed.

A transcript is `$ icarus repl ARGS`, then the greeting, then prompts `icarus[N]> INPUT` each
followed by its answer. The inputs are piped into a real `icarus repl ARGS` (run from the
repository, so the paths it prints are the doc's) and the output must be the transcript without
its prompt lines: what the doc shows is what a user gets. When a program changes (its line
numbers move), `python tests/docs/test_transcripts.py --update` rewrites the answers in the doc
from real runs; read the diff before committing it.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from icarus.cli import cli

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "repl.md"


def transcripts() -> list[tuple[str, str]]:
    text = DOC.read_text(encoding="utf-8")
    return re.findall(r"<!-- transcript (\S+) -->\n```\n(.*?)```", text, re.S)


def replay(body: str) -> tuple[int, list[str], list[str]]:
    """(exit code, the output of replaying a transcript, the transcript without its prompts)."""
    lines = body.splitlines()
    assert lines[0].startswith("$ icarus repl "), "a transcript must start with the command"
    args = shlex.split(lines[0][len("$ icarus "):])
    inputs = [m[2] for line in lines[1:] if (m := PROMPT.fullmatch(line))]
    expected = [line for line in lines[1:] if not PROMPT.fullmatch(line)]
    result = CliRunner().invoke(cli, args, input="".join(i + "\n" for i in inputs))
    return result.exit_code, result.output.splitlines(), expected


PROMPT = re.compile(r"icarus\[(\d+)\]> (.*)")


def test_the_doc_has_transcripts():
    assert {name for name, _ in transcripts()} >= {"subtraction", "driving", "sussman"}


@pytest.mark.parametrize("name, body", transcripts(), ids=[n for n, _ in transcripts()])
def test_a_transcript_reproduces(name: str, body: str, monkeypatch) -> None:
    monkeypatch.chdir(REPO)
    code, output, expected = replay(body)
    assert code == 0, "\n".join(output)
    assert output == expected, (f"docs/repl.md transcript {name} does not reproduce (after a legitimate change, "
                                "`python tests/docs/test_transcripts.py --update` rewrites it)")


def _update() -> None:
    """Rewrite each transcript's answers from a real run, keeping its command and inputs."""
    import os
    os.chdir(REPO)
    text = DOC.read_text(encoding="utf-8")
    for name, body in transcripts():
        code, output, _ = replay(body)
        lines = body.splitlines()
        inputs = [line for line in lines[1:] if PROMPT.fullmatch(line)]
        answers = _answers(lines[0], inputs)
        new = [lines[0], output[0]]
        for prompt, answer in zip(inputs, answers):
            new.append(prompt)
            new.extend(answer)
        text = text.replace(body, "\n".join(new) + "\n")
        print(f"{name}: exit {code}, {len(new)} lines")
    DOC.write_text(text, encoding="utf-8")


def _answers(command: str, inputs: list[str]) -> list[list[str]]:
    """Each input's answer lines: replaying the first k inputs, the lines after those of the first k - 1."""
    out: list[list[str]] = []
    seen = 1
    for k in range(1, len(inputs) + 1):
        body = "\n".join([command, "", *inputs[:k]])
        _, output, _ = replay(body)
        out.append(output[seen:])
        seen = len(output)
    return out


if __name__ == "__main__":
    import sys
    if sys.argv[1:] == ["--update"]:
        _update()
    else:
        print(__doc__)
