"""ICARUS programs as policies for Gymnasium-style environments.

Contract: `ProgramPolicy(program, env)` wraps an `Agent` whose environment is a small shim: each
call ``policy(observation, info)`` hands the agent ``info["percepts"]`` (the raw percepts the env
put there), runs one cognitive cycle, and returns the env's action for the actions the cycle
chose, made by ``env.unwrapped.encode_actions([(name, args), ...])``. The env also says which
actions exist and their resources with ``env.unwrapped.icarus_actions()``. Any Gymnasium env that
offers those two methods and the percepts in `info` can be driven this way; `sim.gym.CityEnv`
does. The policy never steps the env: the caller's loop does, so an ICARUS agent and a learned
policy run in the same loop on the same seeds and the same metrics::

    env = gymnasium.make("icarus/City-v0", scenario="cruiser")
    policy = ProgramPolicy(icarus.load("programs/driving.icr"), env)
    observation, info = env.reset(seed=1)
    while True:
        observation, reward, terminated, truncated, info = env.step(policy(observation, info))
        if terminated or truncated:
            break

Call `policy.reset()` when the env is reset, so goal memory and kept paths start afresh.
"""

from __future__ import annotations

from typing import Any

from .lang.ir import Program
from .runtime.agent import Agent
from .runtime.record import CycleRecord


class _Shim:
    """The environment protocol over an env's per-step info: the policy feeds it, the agent reads it."""

    def __init__(self, actions: dict) -> None:
        self._actions = actions
        self.pending: list[tuple[str, tuple]] = []
        self.info: dict = {}

    def percepts(self):
        return self.info.get("percepts", [])

    def actions(self) -> dict:
        return self._actions

    def execute(self, name: str, args: tuple) -> None:
        self.pending.append((name, tuple(args)))

    def advance(self) -> None:
        """Nothing: the caller steps the real env with the action the policy returns."""

    def events(self) -> list:
        return list(self.info.get("events", []))


class ProgramPolicy:
    """Drive a Gymnasium env with an ICARUS program (see the module docstring)."""

    def __init__(self, program: Program, env: Any, **agent_options: Any) -> None:
        self.env = getattr(env, "unwrapped", env)
        for method in ("icarus_actions", "encode_actions"):
            if not callable(getattr(self.env, method, None)):
                raise TypeError(f"ProgramPolicy needs an env with {method}(); {type(self.env).__name__} has none "
                                "(sim.gym.CityEnv has both)")
        self.program = program
        self._agent_options = agent_options
        self.reset()

    def reset(self) -> None:
        """Start a fresh agent (new goal memory, no kept paths), e.g. after ``env.reset()``."""
        self._shim = _Shim(self.env.icarus_actions())
        self.agent = Agent(self.program, self._shim, **self._agent_options)
        self.last_record: CycleRecord | None = None

    def __call__(self, observation: Any, info: dict) -> Any:
        if "percepts" not in info:
            raise ValueError("ProgramPolicy reads the raw percepts from info['percepts']; this env's info has none")
        shim = self._shim
        shim.info = info
        shim.pending = []
        self.last_record = self.agent.step()
        return self.env.encode_actions(shim.pending)
