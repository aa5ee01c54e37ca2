"""The Ambulance run end to end: `icarus run --trace-json --trace-beliefs`, then `icarus plot`.

What the figure must show (the paper's §5.2, docs/language.md "Continuous matching"): while the emergency level is 8,
(emergency me) has degree 0.8 and (okay-to-go me <first signal>) priority 2 x 0.2 = 0.4, below
cruising's 1.
"""

import struct

from click.testing import CliRunner

from icarus.cli import cli
from icarus.inspect.goalseries import belief_series, goal_series
from icarus.inspect.plot import goal_figure, goal_lines
from icarus.inspect.tracefile import read_trace

CYCLES = 320    # the call comes in while waiting at the first red light, around cycle 250


def test_okay_to_go_drops_below_cruising_while_the_emergency_is_high(tmp_path):
    trace = tmp_path / "ambulance.jsonl"
    result = CliRunner().invoke(cli, ["run", "programs/driving.icr", "--scenario", "ambulance", "--cycles", CYCLES,
                                      "--trace-json", str(trace), "--trace-beliefs", "-q"])
    assert result.exit_code == 0, result.output
    cycles = read_trace(trace).cycles
    series = goal_series(cycles)
    emergency = belief_series(cycles, "(emergency me)")
    go = next(g for g in series.priorities if g.startswith("(okay-to-go me sig-1-1"))
    cruise = next(g for g in series.priorities if g.startswith("(cruising-in-lane"))
    high = [i for i, d in enumerate(emergency) if d is not None and abs(d - 0.8) < 1e-9]
    assert high, "the emergency never reached level 8"
    during = [series.priorities[go][i] for i in high if series.priorities[go][i] is not None]
    assert during and all(abs(p - 0.4) < 1e-9 for p in during)
    assert all(series.priorities[cruise][i] == 1.0 for i in high)
    before = [p for p in series.priorities[go][:high[0]] if p is not None]
    assert before and before[-1] == 2.0                   # no emergency yet: 2 x 1

    out = tmp_path / "goals.png"
    assert CliRunner().invoke(cli, ["plot", str(trace), "-o", str(out), "--belief", "(emergency me)"]).exit_code == 0
    assert struct.unpack(">II", out.read_bytes()[16:24]) == (1000, 500)
    assert set(goal_lines(goal_figure(series))) == set(series.priorities)
