"""The built-in urban driving simulator (knows nothing of ICARUS beyond the environment protocol).

    import sim
    world = sim.load_scenario("default", seed=3)     # a shipped name or a path to a .toml/.json file
    world.execute("*gas", (30,)); world.advance(); world.percepts()

`load_scenario(source, **overrides)` accepts dotted overrides as keyword arguments with `__`
for the dot (`traffic__cars=50`) or a dict via `overrides={"traffic.cars": 50}`.
"""

from .agentcar import ActionError
from .config import ScenarioError, dumps_toml, load_config, scenario_names
from .world import World


def load_scenario(source="default", overrides: dict | None = None, **kw) -> World:
    """Build a World from a shipped scenario name, a TOML/JSON path or a dict, with overrides."""
    over = dict(overrides or {})
    over.update({k.replace("__", "."): v for k, v in kw.items()})
    return World(load_config(source, **{k.replace(".", "__"): v for k, v in over.items()}))


__all__ = ["World", "ScenarioError", "ActionError", "load_scenario", "load_config", "dumps_toml", "scenario_names"]
