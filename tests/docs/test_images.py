"""docs/images are what docs/images/make.py makes from the commands docs/viewing.md shows.

The script runs in its light form (fewer cycles, no browser); the test then checks the facts the
page states against that run: the pictures' sizes are those of the documented commands (and of
the committed files), and the cycle the screenshot's caption names lies in the Ambulance moment,
where the goal the text names has priority 0.4. When the driving program changes the moment,
this fails: rerun `python docs/images/make.py` (with chromium for the screenshot) and update
the caption it prints.
"""

from __future__ import annotations

import importlib.util
import json
import re
import struct
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
IMAGES = REPO / "docs" / "images"


def _make():
    spec = importlib.util.spec_from_file_location("docs_images_make", IMAGES / "make.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def png_size(path: Path) -> tuple[int, int]:
    """Width and height from the PNG's IHDR chunk (independent of matplotlib)."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def made(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("images")
    assert _make().main(["--light", "--out", str(out)]) == 0
    return out


def _default(command: str, option: str) -> str:
    from icarus.cli import cli
    return next(p.default for p in cli.commands[command].params if p.name == option)


def test_the_pictures_have_the_documented_sizes(made) -> None:
    commands = {args[1]: args for args in _make().documented_commands()}
    for command, made_name, committed in (("render", "frame.png", "frame.png"), ("plot", "ambulance-goals.png",
                                                                                   "ambulance-goals.png")):
        args = commands[command]
        size = args[args.index("--size") + 1] if "--size" in args else _default(command, "size")
        expected = tuple(int(n) for n in size.split("x"))
        assert png_size(made / made_name) == expected
        assert png_size(IMAGES / committed) == expected, f"docs/images/{committed}: rerun docs/images/make.py"


def test_the_screenshot_caption_names_a_cycle_of_the_ambulance_moment(made) -> None:
    page = (REPO / "docs" / "viewing.md").read_text(encoding="utf-8")
    caption = _make().CAPTION.search(page)
    assert caption, "docs/viewing.md has no caption of the form make.py knows"
    cycle = int(caption[1])
    first, last, _ = _make().moment(made / "ambulance.jsonl")
    assert first <= cycle <= last, f"the caption's cycle {cycle} is outside the moment {first}-{last}"
    named = re.search(r"The screenshot shows .*?`(\(okay-to-go [^`]+\))` has priority 2 × 0.2 = 0.4", page, re.S)
    assert named, "the text naming the moment's goal is missing"
    records = [json.loads(line) for line in (made / "ambulance.jsonl").read_text().splitlines()]
    at = next(r for r in records if r.get("type") == "cycle" and r["cycle"] == cycle)
    priorities = {g["goal"]: g["priority"] for g in at["goals"]}
    assert priorities.get(named[1]) == pytest.approx(0.4), priorities
    # and, as the text says, below cruising's 1
    assert max(p for g, p in priorities.items() if g.startswith("(cruising-in-lane ")) == pytest.approx(1.0)
