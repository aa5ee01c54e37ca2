"""`CityEnv`: the city simulator as a Gymnasium environment.

Contract: `CityEnv(scenario="default", overrides=None, observation="vector", actions="continuous",
reward=None, terminate_on=("collision", "pedestrian-hit"), max_steps=1000)` follows Gymnasium's
`Env` API. One `step` is one simulator tick (`sim.tick` seconds): the action is applied with
`World.execute`, then `World.advance()`. Observations are `observation.encode` of the percepts
after the tick (a `Box` of `observation.SIZE` float32, or with ``observation="dict"`` a `Dict` of
the same numbers by part). Every `info` carries `percepts` (the raw percepts, as `World.percepts()`
gives them), `events` (the tick's events), `metrics` (`World.metrics()`), and `reward_terms`.

Actions: ``"continuous"`` is a `Box` ``[gas %, brake %, steering-wheel target deg]`` in
``[0, 100] x [0, 100] x [-max_wheel, max_wheel]``; the pedals act as `*brake` when brake > 0,
else `*gas` when gas > 0, else `*cruise`, and the wheel as `*steer` (it moves towards the target at
the car's steer rate). ``"discrete"`` is a `Discrete(len(DISCRETE))` table of pedal settings by
steering changes. Rewards are a weighted sum of per-tick terms (`REWARD_TERMS`); an episode
terminates when a term named in `terminate_on` is non-zero, and is truncated after `max_steps`.

Seeding: `reset(seed=s)` builds the city from the scenario with ``seed = s``; `reset()` without a
seed uses the scenario's own seed the first time and afterwards draws the next seed from the
environment's seeded generator, so a sequence of episodes is reproducible from its first seed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import gymnasium
import numpy as np
from gymnasium import spaces

from ..config import ScenarioError, load_config, parse_assignment
from ..vocabulary import ACTIONS
from ..world import World
from . import observation as obs

# Per-tick reward terms: what each counts, from the change in World.metrics() over the tick.
REWARD_TERMS: dict[str, str] = {
    "progress": "metres driven this tick",
    "collision": "crashes the agent's car was in this tick (caused or not)",
    "collision-caused": "crashes the agent caused this tick",
    "pedestrian-hit": "pedestrians the agent hit this tick",
    "red-light": "red lights the agent ran this tick",
    "stop-sign": "stop signs the agent rolled this tick",
}
_METRIC_OF = {"progress": "distance", "collision": "collisions-involved",
              "collision-caused": "collisions-caused", "pedestrian-hit": "pedestrians-hit",
              "red-light": "red-lights-run", "stop-sign": "stop-signs-run"}
DEFAULT_REWARD: dict[str, float] = {"progress": 0.1, "collision": -100.0, "collision-caused": 0.0,
                                    "pedestrian-hit": -100.0, "red-light": -20.0, "stop-sign": -10.0}

_PEDALS = (("coast", 0.0, 0.0), ("gas-30", 30.0, 0.0), ("gas-100", 100.0, 0.0),
           ("brake-30", 0.0, 30.0), ("brake-100", 0.0, 100.0))
_STEERING = (("hold", None), ("left-15", 15.0), ("right-15", -15.0), ("straighten", 0.0))
DISCRETE: tuple[tuple[str, float, float, str, float | None], ...] = tuple(
    (f"{p}/{s}", gas, brake, s, turn) for p, gas, brake in _PEDALS for s, turn in _STEERING)
"""Discrete actions: (name, gas %, brake %, steering change, degrees). "hold" keeps the wheel's
target, "left-15"/"right-15" move it 15 degrees, "straighten" sets it to 0."""

OBSERVATIONS = ("vector", "dict")
ACTION_KINDS = ("continuous", "discrete")


def _choice(name: str, value, allowed) -> str:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}; got {value!r}")
    return value


def _overrides(given) -> dict:
    """Overrides as a dict from a mapping or from ``KEY=VALUE`` strings (as `icarus run --set`)."""
    if given is None:
        return {}
    if isinstance(given, Mapping):
        return dict(given)
    if isinstance(given, str):
        given = [given]
    return dict(parse_assignment(text) for text in given)


class CityEnv(gymnasium.Env):
    """The urban driving city as a Gymnasium environment (see the module docstring)."""

    metadata = {"render_modes": []}

    def __init__(self, scenario="default", overrides=None, observation: str = "vector",
                 actions: str = "continuous", reward: Mapping[str, float] | None = None,
                 terminate_on: Iterable[str] = ("collision", "pedestrian-hit"), max_steps: int = 1000,
                 render_mode=None):
        self.observation_kind = _choice("observation", observation, OBSERVATIONS)
        self.action_kind = _choice("actions", actions, ACTION_KINDS)
        self.reward_weights = dict(DEFAULT_REWARD)
        for key, weight in (reward or {}).items():
            _choice("a reward term", key, tuple(REWARD_TERMS))
            self.reward_weights[key] = float(weight)
        self.terminate_on = tuple(_choice("a terminate_on term", t, tuple(REWARD_TERMS)) for t in terminate_on)
        if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
            raise ValueError(f"max_steps must be a positive integer; got {max_steps!r}")
        self.max_steps = max_steps
        if render_mode is not None:
            raise ValueError("CityEnv draws nothing itself (render_mode must be None); use `icarus render`")
        self.render_mode = None
        self.scenario = scenario
        self.overrides = _overrides(overrides)
        self._config = load_config(scenario, **{k.replace(".", "__"): v for k, v in self.overrides.items()})
        self.max_wheel = self._config["agent"]["max_wheel"]
        if self.action_kind == "continuous":
            self.action_space = spaces.Box(np.array([0.0, 0.0, -self.max_wheel], dtype=np.float32),
                                           np.array([100.0, 100.0, self.max_wheel], dtype=np.float32))
        else:
            self.action_space = spaces.Discrete(len(DISCRETE))
        vector = spaces.Box(-np.inf, np.inf, shape=(obs.SIZE,), dtype=np.float32)
        if self.observation_kind == "vector":
            self.observation_space = vector
        else:
            self.observation_space = spaces.Dict({
                part: spaces.Box(-np.inf, np.inf, shape=(len(names),) if count == 1 else (count, len(names)),
                                 dtype=np.float32)
                for part, (names, count) in obs.PARTS.items()})
        self.world: World | None = None
        self._next_seed: int | None = None
        self._steps = 0

    # ------------------------------------------------------------------ Gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            episode_seed = int(seed)
        elif self._next_seed is None:
            episode_seed = self._config["seed"]
        else:
            episode_seed = self._next_seed
        self._next_seed = int(self.np_random.integers(0, 2**63 - 1))
        config = dict(self._config, seed=episode_seed)
        self.world = World(config)
        self._steps = 0
        self._metrics = self.world.metrics()
        self._wheel_target = 0.0
        percepts = self.world.percepts()
        return self._observe(percepts), self._info(percepts, [], {t: 0.0 for t in REWARD_TERMS})

    def step(self, action):
        if self.world is None:
            raise RuntimeError("call reset() before step()")
        gas, brake, wheel = self._controls(action)
        w = self.world
        if brake > 0.0:
            w.execute("*brake", (brake,))
        elif gas > 0.0:
            w.execute("*gas", (gas,))
        else:
            w.execute("*cruise", ())
        w.execute("*steer", (wheel,))
        self._wheel_target = wheel
        w.advance()
        self._steps += 1
        metrics = w.metrics()
        terms = {t: float(metrics[m] - self._metrics[m]) for t, m in _METRIC_OF.items()}
        self._metrics = metrics
        reward = float(sum(self.reward_weights[t] * v for t, v in terms.items()))
        terminated = any(terms[t] != 0.0 for t in self.terminate_on)
        truncated = not terminated and self._steps >= self.max_steps
        percepts = w.percepts()
        return self._observe(percepts), reward, terminated, truncated, self._info(percepts, w.events(), terms)

    # ------------------------------------------------------------------ helpers
    def _controls(self, action) -> tuple[float, float, float]:
        if self.action_kind == "discrete":
            a = int(action)
            if not 0 <= a < len(DISCRETE) or a != action:
                raise ValueError(f"a discrete action is an integer 0..{len(DISCRETE) - 1}; got {action!r}")
            _, gas, brake, steering, turn = DISCRETE[a]
            wheel = {"hold": self._wheel_target, "straighten": 0.0}.get(steering)
            if wheel is None:
                wheel = self._wheel_target + turn
            return gas, brake, min(max(wheel, -self.max_wheel), self.max_wheel)
        values = np.asarray(action, dtype=np.float64).reshape(-1)
        if values.shape != (3,) or not np.all(np.isfinite(values)):
            raise ValueError(f"a continuous action is 3 finite numbers [gas %, brake %, wheel deg]; got {action!r}")
        low, high = self.action_space.low.astype(np.float64), self.action_space.high.astype(np.float64)
        gas, brake, wheel = np.clip(values, low, high).tolist()
        return gas, brake, wheel

    def _observe(self, percepts):
        vector = obs.encode(percepts)
        return vector if self.observation_kind == "vector" else obs.split(vector)

    def _info(self, percepts, events, terms) -> dict:
        return {"percepts": percepts, "events": list(events), "metrics": dict(self._metrics),
                "reward_terms": terms, "seed": self.world.config["seed"]}

    # ------------------------------------------------------------------ for ICARUS programs as policies
    def icarus_actions(self) -> dict:
        """The actions an ICARUS program may use here, with their resources (as `World.actions()`)."""
        return dict(ACTIONS)

    def encode_actions(self, actions: Iterable[tuple[str, tuple]]):
        """This env's action for one cycle of ICARUS actions ``[(name, args), ...]``, applied in order
        as the car would apply them (the last pedal action wins; no steering action keeps the wheel's
        target). The discrete space takes the nearest table entry."""
        gas = brake = 0.0
        wheel = self._wheel_target
        for name, args in actions:
            if name == "*gas":
                gas, brake = float(args[0]), 0.0
            elif name == "*brake":
                gas, brake = 0.0, float(args[0])
            elif name == "*cruise":
                gas = brake = 0.0
            elif name == "*steer":
                wheel = float(args[0])
            elif name == "*straighten":
                wheel = 0.0
            else:
                raise ValueError(f"unknown action {name!r}; known actions: {', '.join(ACTIONS)}")
        if self.action_kind == "continuous":
            return np.array([gas, brake, wheel], dtype=np.float64)
        return min(range(len(DISCRETE)), key=lambda i: self._distance(DISCRETE[i], gas, brake, wheel))

    def _distance(self, entry, gas, brake, wheel) -> float:
        _, g, b, steering, turn = entry
        target = {"hold": self._wheel_target, "straighten": 0.0}.get(steering)
        if target is None:
            target = self._wheel_target + turn
        return abs(g - gas) + abs(b - brake) + abs(target - wheel)


def register() -> None:
    """Register ``icarus/City-v0`` (continuous actions) and ``icarus/CityDiscrete-v0``."""
    known = gymnasium.envs.registry
    if "icarus/City-v0" not in known:
        gymnasium.register(id="icarus/City-v0", entry_point="sim.gym.env:CityEnv")
    if "icarus/CityDiscrete-v0" not in known:
        gymnasium.register(id="icarus/CityDiscrete-v0", entry_point="sim.gym.env:CityEnv",
                           kwargs={"actions": "discrete"})


__all__ = ["CityEnv", "DISCRETE", "REWARD_TERMS", "DEFAULT_REWARD", "register", "ScenarioError"]
