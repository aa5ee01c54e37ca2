"""Actions the simulator rejects are a runtime diagnostic naming the skill, exit 1 (issue 13, §3).

Before, `(*gas 1e400)`, NaN, a symbol or a 401-digit integer reached the simulator's ValueError
(or OverflowError) and ended in "internal error", exit 2. A literal 1e400 is now E0108 at check
time, so the infinite and NaN values here are computed at run time, which check cannot see.
"""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from icarus.cli import cli

PROGRAM = """(options :environment city)
(create-concepts ((fast ?self) :percepts ((self ?self speed ?speed)) :tests ((> ?speed 100))))
(create-skills
  ((fast ?self)
   :percepts ((self ?self))
   :actions ((*gas ARG))))
(create-goals ((fast me)))
"""


@pytest.mark.parametrize("arg,shown", [
    ("(* 1e300 1e300)", "inf"),                                  # overflows to infinity
    ("(- (* 1e300 1e300) (* 1e300 1e300))", "nan"),              # inf - inf
    ("'fast", "fast"),                                           # a symbol
    ("1" + "0" * 400, "<an integer of about 401 digits>"),       # 401 digits: not a float
])
def test_a_rejected_action_names_the_skill_and_exits_1(tmp_path, arg, shown):
    program = tmp_path / "gas.icr"
    program.write_text(PROGRAM.replace("ARG", arg))
    result = CliRunner().invoke(cli, ["run", str(program), "--cycles", "3", "-q"])
    assert result.exit_code == 1, result.output
    # the action stands on line 6, column 14 of the program: `   :actions (` is 13 characters
    assert f"icarus run: {program}:6:14: the environment rejected the action (*gas {shown}) of skill " \
           "`(fast ?self)` (for goal (fast me)): " in result.output
    assert "internal error" not in result.output
