"""The city for the reinforcement-learning ecosystem: a Gymnasium environment (optional extra).

    pip install -e '.[gym]'
    import gymnasium, sim.gym
    env = gymnasium.make("icarus/City-v0", scenario="cruiser", overrides=["pedestrians.jaywalk=0.1"])
    observation, info = env.reset(seed=3)

Importing this package registers ``icarus/City-v0`` (continuous actions) and
``icarus/CityDiscrete-v0``; ``gymnasium.make("sim.gym:icarus/City-v0")`` imports it for you.
The environment knows nothing of ICARUS; `icarus.policy.ProgramPolicy` drives it with a program.
See docs/gymnasium.md.
"""

try:
    import gymnasium  # noqa: F401
except ImportError as e:  # pragma: no cover - exercised only without the extra
    raise ImportError("sim.gym needs Gymnasium: pip install -e '.[gym]' (or pip install gymnasium)") from e

from . import observation
from .env import DEFAULT_REWARD, DISCRETE, REWARD_TERMS, CityEnv, register

register()

__all__ = ["CityEnv", "DISCRETE", "DEFAULT_REWARD", "REWARD_TERMS", "observation", "register"]
