"""Load-and-check time of a generated 200-clause program (target: well under 100 ms).

Prints a table: the cold first check in a fresh process (Lark grammar built), and the median of
several warm checks (parser cached), for 200 and 1,000 concept clauses plus skills and goals.
Run: `python benchmarks/load_check.py`.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time

from icarus.lang.loader import check_text

RUNS = 15


def program(concepts: int) -> str:
    """A blocks-like program: ``concepts`` concept clauses in a hierarchy, a skill and a goal per 10."""
    lines = ["(create-concepts"]
    for i in range(concepts):
        if i % 4 == 0:
            lines.append(f"  ((c{i} ?x ?y) :percepts ((block ?x xpos ?x1 ypos ?y1) (block ?y xpos ?x2 ypos ?y2 height ?h))"
                         f" :tests ((equal ?x1 ?x2) (>= ?y1 ?y2) (<= ?y1 (+ ?y2 ?h))))")
        else:
            base = i - i % 4
            lines.append(f"  ((c{i} ?x ?y) :percepts ((block ?x) (block ?y)) :relations ((c{base} ?x ?y) "
                         f"(not (c{base} ?y ?x))))")
    lines.append(")")
    lines.append("(create-skills")
    for i in range(0, concepts, 10):
        lines.append(f"  ((c{i} ?x ?y) :percepts ((block ?x) (block ?y)) :start ((c{i + 1} ?x ?y)) :actions ((*stack ?x ?y)))")
    lines.append(")")
    lines.append("(create-goals " + " ".join(f"(c{i} a b)" for i in range(concepts)) + ")")
    return "\n".join(lines) + "\n"


def warm(text: str) -> float:
    times = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        result = check_text(text)
        times.append(time.perf_counter() - t0)
        assert result.ok, result.diagnostics[:3]
    return statistics.median(times) * 1000


def cold(concepts: int) -> float:
    code = ("import time, sys; sys.path.insert(0, 'benchmarks'); from load_check import program; "
            "from icarus.lang.loader import check_text; t=program(%d); t0=time.perf_counter(); "
            "check_text(t); print((time.perf_counter()-t0)*1000)" % concepts)
    runs = [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
            for _ in range(5)]
    return statistics.median(runs)


def main() -> None:
    print(f"{'clauses':>8} {'lines':>6} {'warm median ms':>15} {'cold first ms':>14}")
    for concepts in (200, 1000):
        text = program(concepts)
        print(f"{concepts:>8} {text.count(chr(10)):>6} {warm(text):>15.1f} {cold(concepts):>14.1f}")


if __name__ == "__main__":
    main()
