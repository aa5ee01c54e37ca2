"""Gymnasium wrapper overhead: steps per second of sim.gym.CityEnv against the raw simulator.

    pip install -e '.[gym]' && python benchmarks/gym_speed.py [--steps N] [--runs R]

Rows, in one process and one run (the machine may be shared: compare rows, not runs):
- raw sim: `World.execute` (pedals, wheel) + `advance()` + `percepts()` per tick, as the env does;
- env (vector / dict observation, continuous / discrete actions): `CityEnv.step` with a fixed
  action, so the difference to the raw row is the observation encoding, rewards and info;
- ICARUS on the raw sim: `icarus.Agent(driving.icr, World).step()`;
- ICARUS through the env: `ProgramPolicy(driving.icr, env)` + `env.step`.
Each figure is the median of R runs of N steps on the default scenario.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium
import numpy as np

import icarus
import sim
import sim.gym
from icarus.policy import ProgramPolicy

ACTION = np.array([40.0, 0.0, 0.0])


def raw_sim(steps: int, seed: int) -> float:
    w = sim.load_scenario("default", seed=seed)
    t0 = time.perf_counter()
    for _ in range(steps):
        w.execute("*gas", (40.0,))
        w.execute("*steer", (0.0,))
        w.advance()
        w.percepts()
    return steps / (time.perf_counter() - t0)


def env_rate(steps: int, seed: int, **kwargs) -> float:
    env = sim.gym.CityEnv(max_steps=10**9, terminate_on=(), **kwargs)
    env.reset(seed=seed)
    action = ACTION if env.action_kind == "continuous" else 2
    t0 = time.perf_counter()
    for _ in range(steps):
        env.step(action)
    return steps / (time.perf_counter() - t0)


def icarus_raw(steps: int, seed: int, program) -> float:
    agent = icarus.Agent(program, sim.load_scenario("default", seed=seed))
    t0 = time.perf_counter()
    for _ in range(steps):
        agent.step()
    return steps / (time.perf_counter() - t0)


def icarus_env(steps: int, seed: int, program) -> float:
    env = gymnasium.make("icarus/City-v0", max_steps=10**9)
    policy = ProgramPolicy(program, env)
    obs, info = env.reset(seed=seed)
    t0 = time.perf_counter()
    for _ in range(steps):
        obs, _, _, _, info = env.step(policy(obs, info))
    return steps / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    program = icarus.load("programs/driving.icr")
    rows = [
        ("raw sim (execute + advance + percepts)", lambda s: raw_sim(args.steps, s)),
        ("env: vector obs, continuous actions", lambda s: env_rate(args.steps, s)),
        ("env: dict obs, continuous actions", lambda s: env_rate(args.steps, s, observation="dict")),
        ("env: vector obs, discrete actions", lambda s: env_rate(args.steps, s, actions="discrete")),
        ("ICARUS driving.icr on the raw sim", lambda s: icarus_raw(args.steps, s, program)),
        ("ICARUS driving.icr through the env", lambda s: icarus_env(args.steps, s, program)),
    ]
    figures = {label: [] for label, _ in rows}
    for run in range(args.runs):          # interleaved, so machine noise hits every row alike
        for label, fn in rows:
            figures[label].append(fn(run))
    base = statistics.median(figures[rows[0][0]])
    icarus_base = statistics.median(figures[rows[4][0]])
    print(f"{'case':42} {'steps/s':>9} {'vs raw':>7}   (median of {args.runs} x {args.steps} steps)")
    for i, (label, _) in enumerate(rows):
        med = statistics.median(figures[label])
        ref = icarus_base if i >= 4 else base
        print(f"{label:42} {med:9.0f} {med / ref:7.2f}")


if __name__ == "__main__":
    main()
