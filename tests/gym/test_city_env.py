"""The city as a Gymnasium environment (sim.gym) and ICARUS programs as its policies (icarus.policy)."""

from __future__ import annotations

import random
import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")  # installed by the test extra; CI always has it

import sim  # noqa: E402
import sim.gym  # noqa: E402  (registers the ids)
from gymnasium.utils.env_checker import check_env  # noqa: E402
from sim.gym import DISCRETE, CityEnv, observation  # noqa: E402

import icarus  # noqa: E402
from icarus.policy import ProgramPolicy  # noqa: E402

DRIVING = "programs/driving.icr"


@pytest.mark.parametrize("kwargs", [{}, {"observation": "dict"}, {"actions": "discrete"},
                                    {"actions": "discrete", "observation": "dict"}])
def test_check_env_passes(kwargs):
    env = gymnasium.make("icarus/City-v0", **kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the checker's advice on unbounded/unnormalised Boxes
        check_env(env.unwrapped)


def test_registered_ids_and_module_prefix():
    assert gymnasium.make("icarus/CityDiscrete-v0").unwrapped.action_space == gymnasium.spaces.Discrete(len(DISCRETE))
    env = gymnasium.make("sim.gym:icarus/City-v0")
    assert env.unwrapped.action_space.shape == (3,)


def _rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    seen = [obs]
    for a in actions:
        obs, *_ = env.step(a)
        seen.append(obs)
    return np.stack(seen)


def test_same_seed_same_observations_and_different_seed_differs():
    rng = np.random.default_rng(0)
    actions = [np.array([rng.uniform(0, 100), 0.0, rng.uniform(-30, 30)]) for _ in range(60)]
    a = _rollout(CityEnv(), 4, actions)
    b = _rollout(CityEnv(), 4, actions)
    c = _rollout(CityEnv(), 5, actions)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_reset_without_seed_is_reproducible_from_the_first_seed():
    def seeds(env):
        out = [env.reset(seed=11)[1]["seed"]]
        out += [env.reset()[1]["seed"] for _ in range(3)]
        return out
    first, second = seeds(CityEnv()), seeds(CityEnv())
    assert first == second and first[0] == 11 and len(set(first)) == 4
    # With no seed at all the scenario's own seed is used (default.toml says seed = 0 unless changed).
    assert CityEnv().reset()[1]["seed"] == sim.load_config("default")["seed"]


def test_random_policy_runs_1000_steps_inside_the_spaces():
    for kind in ("continuous", "discrete"):
        env = CityEnv(actions=kind, max_steps=250)
        env.action_space.seed(3)
        obs, _ = env.reset(seed=2)
        episodes = 1
        for _ in range(1000):
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            assert env.observation_space.contains(obs) and np.isfinite(reward)
            if terminated or truncated:
                episodes += 1
                obs, _ = env.reset()
        assert episodes >= 4  # max_steps=250 truncates at the latest every 250 steps


def test_icarus_program_through_gymnasium_drives_exactly_as_on_the_raw_simulator():
    # Independent check: the same program, scenario and seed run by icarus.Agent directly on
    # sim.World must leave the world in the same state, bit for bit, after 1,000 cycles.
    program = icarus.load(DRIVING)
    world = sim.load_scenario("default", seed=3)
    direct = icarus.Agent(program, world)
    for _ in range(1000):
        direct.step()
    env = gymnasium.make("icarus/City-v0", scenario="default", max_steps=5000)
    policy = ProgramPolicy(program, env)
    obs, info = env.reset(seed=3)
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        assert not (terminated or truncated)
    assert env.unwrapped.world.state_hash() == world.state_hash()
    assert info["metrics"] == world.metrics() and info["metrics"]["distance"] > 100


def test_rewards_are_the_weighted_metric_changes():
    env = CityEnv(reward={"progress": 1.0}, max_steps=200)
    env.reset(seed=1)
    total = 0.0
    for _ in range(200):
        _, reward, terminated, truncated, info = env.step(np.array([60.0, 0.0, 0.0]))
        total += reward
        if terminated or truncated:
            break
    m = info["metrics"]
    assert m["collisions-involved"] == m["pedestrians-hit"] == m["red-lights-run"] == m["stop-signs-run"] == 0
    assert truncated and total == pytest.approx(m["distance"]) and m["distance"] > 50


def test_a_crash_terminates_the_episode_and_is_a_reward_term():
    env = CityEnv(max_steps=600)
    env.reset(seed=0)
    for step in range(600):
        # full gas, wheel 20 degrees right: off the road into a building within a few seconds
        _, reward, terminated, truncated, info = env.step(np.array([100.0, 0.0, -20.0]))
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info["events"][-1]["kind"] == "crash" and info["events"][-1]["fault"] == "me"
    terms = info["reward_terms"]
    assert terms["collision"] == terms["collision-caused"] == 1.0
    # default weights: 0.1 per metre, -100 per crash, 0 for "caused"
    assert reward == pytest.approx(0.1 * terms["progress"] - 100.0)


def test_truncation_and_terminate_on_nothing():
    env = CityEnv(max_steps=5, terminate_on=())
    env.reset(seed=0)
    flags = [env.step(np.zeros(3))[3] for _ in range(5)]
    assert flags == [False, False, False, False, True]


def test_overrides_as_strings_or_mapping_and_their_errors():
    env = CityEnv(overrides=["traffic.cars=3", "pedestrians.count=0"])
    env.reset(seed=0)
    assert env.unwrapped.world.traffic.n == 3
    assert CityEnv(overrides={"traffic.cars": 2}).reset(seed=0) is not None
    with pytest.raises(sim.ScenarioError, match="traffic"):
        CityEnv(overrides=["traffic.carz=3"])
    with pytest.raises(sim.ScenarioError, match="KEY=VALUE"):
        CityEnv(overrides=["traffic.cars"])


@pytest.mark.parametrize("kwargs, message", [
    ({"observation": "pixels"}, "observation must be one of 'vector', 'dict'"),
    ({"actions": "box"}, "actions must be one of"),
    ({"reward": {"speed": 1}}, "a reward term must be one of 'progress'"),
    ({"terminate_on": ["crash"]}, "terminate_on term"),
    ({"max_steps": 0}, "max_steps must be a positive integer"),
])
def test_bad_settings_name_the_allowed_values(kwargs, message):
    with pytest.raises(ValueError, match=message):
        CityEnv(**kwargs)


def test_bad_actions_are_refused_clearly():
    env = CityEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="3 finite numbers"):
        env.step(np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(ValueError, match="3 finite numbers"):
        env.step([1.0, 2.0])
    discrete = CityEnv(actions="discrete")
    discrete.reset(seed=0)
    with pytest.raises(ValueError, match="integer 0..19"):
        discrete.step(20)


def test_encode_actions_follows_the_cars_own_rules():
    env = CityEnv()
    env.reset(seed=0)
    # the last pedal action wins; no steering action keeps the target (0 after reset)
    assert env.encode_actions([("*gas", (30,)), ("*brake", (70,))]).tolist() == [0.0, 70.0, 0.0]
    assert env.encode_actions([("*steer", (12.5,)), ("*cruise", ())]).tolist() == [0.0, 0.0, 12.5]
    env.step(np.array([0.0, 0.0, 20.0]))
    assert env.encode_actions([]).tolist() == [0.0, 0.0, 20.0]
    assert env.encode_actions([("*straighten", ())]).tolist() == [0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="unknown action"):
        env.encode_actions([("*honk", ())])
    d = CityEnv(actions="discrete")
    d.reset(seed=0)
    assert DISCRETE[d.encode_actions([("*brake", (100,))])][0] == "brake-100/hold"
    assert DISCRETE[d.encode_actions([("*gas", (35,)), ("*steer", (15,))])][0] == "gas-30/left-15"


def test_observation_does_not_depend_on_percept_order_and_matches_the_feature_names():
    world = sim.load_scenario("default", seed=2)
    for _ in range(30):
        world.advance()
    percepts = world.percepts()
    shuffled = list(percepts)
    random.Random(1).shuffle(shuffled)
    v = observation.encode(percepts)
    assert v.shape == (observation.SIZE,) == (len(observation.FEATURES),)
    assert np.array_equal(v, observation.encode(shuffled))
    me = next(p[2] for p in percepts if p[0] == "self")
    named = dict(zip(observation.FEATURES, v.tolist()))
    assert named["self.speed"] == pytest.approx(me["speed"], rel=1e-6)
    assert named["self.lanes"] == me["lanes"]
    cars = sorted((p for p in percepts if p[0] == "car"), key=lambda p: (p[2]["distance"], p[1]))
    assert named["cars[0].present"] == 1.0
    assert named["cars[0].forward"] == pytest.approx(cars[0][2]["forward"], rel=1e-6)
    parts = observation.split(v)
    assert parts["cars"].shape == (observation.N_CARS, len(observation.CAR))


def test_policy_needs_an_env_that_speaks_icarus():
    class Plain:
        pass
    with pytest.raises(TypeError, match="icarus_actions"):
        ProgramPolicy(icarus.load(DRIVING), Plain())
