"""Fuzzing the front end, the runtime and the scenario loader with mutated shipped files (issue 13).

A seeded mutator applies one to three edits (delete, insert a syntax-laden or extreme token,
duplicate, swap lines, swap names, extreme numbers, truncate, bad bytes, deep nesting) to a shipped
program or scenario, then:

- a program is checked (``check_file``) and its diagnostics rendered; a program that loads runs
  ``CYCLES`` cycles in its environment (a small city, or its classic world);
- a scenario is loaded (``sim.load_scenario``) and, when valid, advanced ``CYCLES`` ticks.

The guarantees asserted (docs/reliability.md): no exception escapes other than the documented ones
(diagnostics, ``RuntimeProblem``, ``ScenarioError``), every diagnostic lies inside its file (line,
column and offsets), rendered diagnostics stay small, and no case takes longer than ``LIMIT``
seconds (an alarm marks it a hang). ``python benchmarks/fuzz.py [CASES] [SEED]`` runs 10,000 cases
by default and prints the table of outcomes; ``tests/fuzz/test_fuzz.py`` runs a few hundred.
"""

from __future__ import annotations

import collections
import random
import signal
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import sim  # noqa: E402

import icarus  # noqa: E402
from icarus.lang.loader import check_file  # noqa: E402
from icarus.lang.render import render_all_text  # noqa: E402

CYCLES = 3
LIMIT = 30  # seconds per case before it counts as a hang

# Each shipped program with the environment it runs in ("city", or a classic world's spec).
PROGRAMS = {
    "programs/driving.icr": "city",
    "programs/blocks.icr": "blocks:b,a/c",
    "programs/examples/blocks.icr": "blocks",
    "programs/subtraction.icr": "subtraction:805-237",
    "programs/classic/blocksworld.icr": "blocksworld",
    "programs/classic/tower-of-hanoi.icr": "tower-of-hanoi:disks=3",
    "programs/classic/gripper.icr": "gripper",
}
SCENARIOS = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "sim" / "scenarios").glob("*.toml"))
SMALL_CITY = """name = "fuzz"
description = "a small city for fuzzing"
seed = 3
[city]
h_streets = 2
v_streets = 2
[traffic]
cars = 3
[pedestrians]
count = 3
"""

TOKENS = ["(", ")", "((", "))", "'", '"', ";", "#|", "|#", "?x", "?", ":percepts", ":tests", ":relations",
          ":actions", ":subgoals", ":priority", ":pivot", ":tolerance 0", "nil", "t", "1e400", "-1e400", "nan",
          "inf", "-0.0", "1e-320", "9" * 400, "7" * 5000, "\t", "\u00e9", "\u2028", "(not ", "(+ 1 ", "(*gas ",
          "*steer", "(create-concepts ", "(create-skills ", "(create-goals ", "(options :combiner min)",
          "(" * 99, ")" * 99, "(" * 150, ")" * 150, "'" * 120, "`", ",", "#'", "\\"]
EXTREME_NUMBERS = ["0", "-1", "1e308", "-1e308", "1e-308", "1e400", "3" * 400, "4" * 4301, "0.0", "-0",
                   "100000000000000000000", "nan", "1e9"]
BAD_BYTES = [b"\xff", b"\xef\xbb\xbf", b"\x00", b"\xc3", b"\xed\xa0\x80", b"\r", b"\r\n"]
TOML_TOKENS = ["[", "]", "[[events]]", "=", '"', "'''", "#", "cars = 20", "at = 1e400", "x = " + "[" * 120,
               "]" * 120, "text = \"<!--<script>\"", "seed = -1", "seed = " + "9" * 5000, "lanes = 0",
               "tick = 0", "count = 1e9", "\u00e9", "\ufeff", "inf", "nan", "{", "}", "h_streets = 1"]


@dataclass
class Case:
    kind: str        # "program" or "scenario"
    origin: str      # the shipped file it was mutated from
    data: bytes
    edits: list[str]


def _mutate_text(text: str, rng: random.Random, tokens: list[str]) -> tuple[str, str]:
    n = len(text)
    op = rng.choice(["delete", "insert", "insert", "duplicate", "swap-lines", "rename", "number", "truncate",
                     "wrap-deep"])
    i = rng.randrange(n + 1)
    if op == "delete":
        j = min(n, i + rng.randint(1, 20))
        return text[:i] + text[j:], f"delete {i}:{j}"
    if op == "insert":
        token = rng.choice(tokens)
        return text[:i] + token + text[i:], f"insert {token[:12]!r} at {i}"
    if op == "duplicate":
        j = min(n, i + rng.randint(1, 200))
        k = rng.randrange(n + 1)
        return text[:k] + text[i:j] + text[k:], f"duplicate {i}:{j} at {k}"
    if op == "swap-lines":
        lines = text.split("\n")
        a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[a], lines[b] = lines[b], lines[a]
        return "\n".join(lines), f"swap lines {a + 1},{b + 1}"
    if op == "rename":
        words = sorted({w for w in text.replace("(", " ").replace(")", " ").split() if w.isidentifier() or "-" in w})
        if len(words) >= 2:
            a, b = rng.sample(words, 2)
            return text.replace(a, b, rng.randint(1, 3)), f"rename {a[:15]} -> {b[:15]}"
        return text, "rename (nothing)"
    if op == "number":
        spots = [k for k in range(n) if text[k].isdigit() and (k == 0 or not text[k - 1].isalnum())]
        if spots:
            k = rng.choice(spots)
            end = k
            while end < n and (text[end].isdigit() or text[end] in ".eE"):
                end += 1
            value = rng.choice(EXTREME_NUMBERS)
            return text[:k] + value + text[end:], f"number at {k} -> {value[:12]}"
        return text, "number (none)"
    if op == "truncate":
        return text[:i], f"truncate at {i}"
    depth = rng.choice([98, 99, 100, 101, 150])
    j = min(n, i + rng.randint(1, 30))
    return text[:i] + "(" * depth + text[i:j] + ")" * depth + text[j:], f"wrap {i}:{j} in {depth} ( )"


def make_case(rng: random.Random) -> Case:
    """One mutated shipped file: three programs for every scenario."""
    if rng.random() < 0.75:
        kind, origin, tokens = "program", rng.choice(sorted(PROGRAMS)), TOKENS
    else:
        kind, origin, tokens = "scenario", rng.choice(SCENARIOS), TOML_TOKENS
    text = (ROOT / origin).read_text(encoding="utf-8")
    edits = []
    for _ in range(rng.randint(1, 3)):
        text, edit = _mutate_text(text, rng, tokens)
        edits.append(edit)
    data = text.encode("utf-8")
    if rng.random() < 0.08:
        bad = rng.choice(BAD_BYTES)
        k = 0 if bad == b"\xef\xbb\xbf" else rng.randrange(len(data) + 1)
        data = data[:k] + bad + data[k:]
        edits.append(f"bytes {bad!r} at {k}")
    return Case(kind, origin, data, edits)


class Hang(Exception):
    """The case ran longer than LIMIT seconds."""


def _alarm(signum, frame):
    raise Hang()


def outside(diagnostic, source) -> bool:
    """Whether a diagnostic points outside its file (or has a position in a file that has none)."""
    span = diagnostic.span
    if span is None:
        return False
    if source is None:
        return True
    if not (1 <= span.line <= source.line_count and 1 <= span.end_line <= source.line_count):
        return True
    if not (1 <= span.col <= len(source.line_text(span.line)) + 1):
        return True
    return not (0 <= span.start <= span.end <= len(source.text))


def run_program(path: Path, origin: str, city: Path) -> str:
    result = check_file(path)
    source = result.source
    if any(outside(d, source) for d in result.diagnostics):
        bad = next(d for d in result.diagnostics if outside(d, source))
        return f"FAIL diagnostic outside its file: {bad.code} at {bad.span}"
    sources = {source.name: source} if source is not None else {}
    text = render_all_text(list(result.diagnostics), sources, 1)
    if len(text) > 2000 + 1500 * len(result.diagnostics):
        return f"FAIL rendered diagnostics too long ({len(text):,} characters)"
    if not result.ok:
        return "program: errors (diagnostics)"
    spec = PROGRAMS[origin]
    if spec == "city":
        environment = sim.load_scenario(str(city))
    else:
        from icarus.worlds import open_world
        environment = open_world(spec)
    try:
        agent = icarus.Agent(result.program, environment)
        for _ in range(CYCLES):
            agent.step()
    except icarus.RuntimeProblem:
        return "program: loaded, runtime problem"
    return "program: loaded and ran" + (" (warnings)" if result.diagnostics else "")


def run_scenario(path: Path) -> str:
    try:
        world = sim.load_scenario(str(path))
    except sim.ScenarioError:
        return "scenario: error (message)"
    for _ in range(CYCLES):
        world.advance()
    return "scenario: loaded and ran"


def run_case(case: Case, workdir: Path, city: Path) -> str:
    """The outcome of one case (see the module docstring); ``FAIL ...`` when a guarantee is broken."""
    path = workdir / ("case.icr" if case.kind == "program" else "case.toml")
    path.write_bytes(case.data)
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(LIMIT)
    try:
        if case.kind == "program":
            return run_program(path, case.origin, city)
        return run_scenario(path)
    except Hang:
        return f"FAIL hang (over {LIMIT} s)"
    except Exception as error:  # noqa: BLE001 - what the fuzzer is looking for
        frame = traceback.extract_tb(error.__traceback__)[-1]
        return f"FAIL uncaught {type(error).__name__} at {Path(frame.filename).name}:{frame.lineno}"
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def fuzz(cases: int, seed: int = 0, progress=None) -> tuple[collections.Counter, list[tuple[int, Case, str]]]:
    """Run ``cases`` seeded cases; the outcome counts and the failing cases (index, case, outcome)."""
    rng = random.Random(seed)
    counts: collections.Counter = collections.Counter()
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        city = workdir / "city.toml"
        city.write_text(SMALL_CITY, encoding="utf-8")
        for index in range(cases):
            case = make_case(rng)
            outcome = run_case(case, workdir, city)
            counts[outcome] += 1
            if outcome.startswith("FAIL"):
                failures.append((index, case, outcome))
            if progress is not None:
                progress(index)
    return counts, failures


def main() -> None:
    cases = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    t0 = time.perf_counter()
    counts, failures = fuzz(cases, seed, progress=lambda i: print(f"\r{i + 1:,} cases", end="", file=sys.stderr)
                            if (i + 1) % 100 == 0 else None)
    seconds = time.perf_counter() - t0
    print(file=sys.stderr)
    print(f"{cases:,} mutated cases (seed {seed}) in {seconds:.0f} s\n")
    print(f"| {'outcome':<58} | {'cases':>6} |")
    print(f"|{'-' * 60}|{'-' * 8}|")
    for outcome, n in sorted(counts.items(), key=lambda kv: (kv[0].startswith("FAIL"), -kv[1])):
        print(f"| {outcome[:58]:<58} | {n:>6,} |")
    print(f"\nfailures: {len(failures)}")
    for index, case, outcome in failures[:20]:
        print(f"  case {index}: {outcome}: {case.origin} after {'; '.join(case.edits)}")


if __name__ == "__main__":
    main()
