"""Regenerate the pictures in docs/ from the commands docs/viewing.md shows, so they cannot drift.

    python docs/images/make.py            # rewrite docs/images/*.png (the screenshot needs chromium)
    python docs/images/make.py --light --out DIR   # what the test suite runs: fewer cycles, no browser

It reads the first ```sh block of docs/viewing.md (the Ambulance run, then `view`, `plot` and
`render`), runs each command with `icarus` from this checkout in a scratch directory, and copies:
`goals.png` to ambulance-goals.png, `frame.png` to frame.png, and a screenshot of `replay.html`
at the Ambulance moment to replay.png. The moment is found in the trace, not chosen by hand: the
middle of the first run of cycles in which an `okay-to-go` goal has priority 0.4 (emergency level
8: 2 x 0.2), and the caption of replay.png in docs/viewing.md must name a cycle in that run
(tests/docs/test_images.py checks it). `--light` runs the same commands with `--cycles` cut to
what reaches the moment, skips the screenshot, copies nothing unless `--out` is given, and then
also leaves the trace there (ambulance.jsonl) for the test to read.
"""

from __future__ import annotations

import argparse
import json
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
DOCS = HERE.parent
REPO = DOCS.parent
LIGHT_CYCLES = 320            # the Ambulance moment starts near cycle 250
OUTPUTS = {"goals.png": "ambulance-goals.png", "frame.png": "frame.png"}
CAPTION = re.compile(r"!\[The replay page at cycle (\d+) of the Ambulance run\]\(images/replay\.png\)")


def documented_commands() -> list[list[str]]:
    """The commands of the first ```sh block of docs/viewing.md (backslash continuations joined)."""
    text = (DOCS / "viewing.md").read_text(encoding="utf-8")
    block = re.search(r"```sh\n(.*?)```", text, re.S)[1]
    return [shlex.split(line) for line in block.replace("\\\n", " ").splitlines() if line.strip()]


def moment(trace: Path) -> tuple[int, int, int]:
    """(first, last, middle) cycle of the first run of cycles with an okay-to-go goal at priority 0.4."""
    run: list[int] = []
    with open(trace, encoding="utf-8") as handle:
        for line in handle:
            record = json.loads(line)
            if record.get("type") != "cycle":
                continue
            hit = any(g["goal"].startswith("(okay-to-go ") and abs(g["priority"] - 0.4) < 1e-6
                      and g.get("status") != "retracted" for g in record["goals"])
            if hit and (not run or record["cycle"] == run[-1] + 1):
                run.append(record["cycle"])
            elif run:
                break
    if not run:
        raise SystemExit(f"{trace}: no cycle has an okay-to-go goal at priority 0.4")
    return run[0], run[-1], run[(len(run) - 1) // 2]


def run_commands(work: Path, light: bool) -> None:
    for args in documented_commands():
        assert args[0] == "icarus", args
        if light and "--cycles" in args:
            args[args.index("--cycles") + 1] = str(LIGHT_CYCLES)
        command = [sys.executable, "-m", "icarus", *args[1:], *(["--force"] if args[1] in ("view", "plot", "render") else [])]
        done = subprocess.run(command, cwd=work, capture_output=True, text=True)
        if done.returncode != 0:
            raise SystemExit(f"{shlex.join(args)} failed ({done.returncode}):\n{done.stderr}")


def screenshot(page: Path, cycle: int, out: Path) -> None:
    """The replay page at ``cycle``, 1300 pixels wide, by headless chromium (selenium)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium") or shutil.which("chromium-browser") or ""
    with tempfile.TemporaryDirectory() as profile:
        for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
                     "--disable-background-networking", "--disable-dev-shm-usage", f"--user-data-dir={profile}",
                     "--window-size=1300,1150", "--force-device-scale-factor=1"):
            options.add_argument(flag)
        driver = webdriver.Chrome(service=Service(executable_path=shutil.which("chromedriver")), options=options)
        try:
            driver.get(page.as_uri())
            driver.execute_script(
                "const s = document.getElementById('scrub'), d = JSON.parse(document.getElementById('trace-data')"
                ".textContent); s.value = d.frames.findIndex(f => f.c === arguments[0]);"
                "s.dispatchEvent(new Event('input'));", cycle)
            shown = driver.find_element("id", "cycle").text
            if shown != str(cycle):
                raise SystemExit(f"the page shows cycle {shown}, not {cycle}")
            height = driver.execute_script("return document.documentElement.scrollHeight")
            driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",        # the whole page, one shot
                                   {"width": 1300, "height": height, "deviceScaleFactor": 1, "mobile": False})
            driver.save_screenshot(str(out))
        finally:
            driver.quit()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--light", action="store_true", help="fewer cycles and no screenshot (for the tests)")
    parser.add_argument("--out", type=Path, help="where to put the images (default: docs/images, unless --light)")
    args = parser.parse_args(argv)
    out = args.out if args.out is not None else (None if args.light else HERE)
    with tempfile.TemporaryDirectory() as scratch:
        work = Path(scratch)
        run_commands(work, args.light)
        trace = next(work.glob("*.jsonl"))
        first, last, middle = moment(trace)
        print(f"the Ambulance moment: cycles {first}-{last}; the screenshot shows cycle {middle}")
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            for made, name in OUTPUTS.items():
                shutil.copyfile(work / made, out / name)
            if args.light:
                shutil.copyfile(trace, out / trace.name)
            else:
                screenshot(work / "replay.html", middle, out / "replay.png")
            print(f"wrote {', '.join(sorted(OUTPUTS.values()) + ([] if args.light else ['replay.png']))} in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
