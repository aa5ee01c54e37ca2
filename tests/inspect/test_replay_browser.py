"""The replay page in a real headless browser (Debian's chromium + chromedriver via selenium).

Skips, saying why, when selenium, chromium or chromedriver is missing (install them with
`apt-get install -y chromium chromium-driver` and `pip install -e '.[test]'`).
"""

import shutil

import pytest
from click.testing import CliRunner

from icarus.cli import cli

webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed (pip install -e '.[test]')")

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(not (CHROMIUM and DRIVER),
                                reason="no browser: apt-get install -y chromium chromium-driver")


@pytest.fixture
def browser(tmp_path):
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-dev-shm-usage", f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1400,1000"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=DRIVER), options=options)
    yield driver
    driver.quit()


def test_page_loads_shows_first_frame_and_steps(trace_file, tmp_path, browser):
    page = tmp_path / "replay.html"
    assert CliRunner().invoke(cli, ["view", str(trace_file), "-o", str(page)]).exit_code == 0
    browser.get(page.as_uri())
    cycle = browser.find_element("id", "cycle")
    assert cycle.text == "0"
    rows = browser.find_elements("css selector", "#goals tbody tr")
    assert [r.find_element("css selector", "td.goal").text for r in rows] == ["(cruising me)", "(stopped me)"]
    browser.find_element("id", "forward").click()
    assert cycle.text == "1"
    for _ in range(3):
        browser.find_element("id", "forward").click()
    assert cycle.text == "4"
    goals = [r.find_element("css selector", "td.goal").text for r in browser.find_elements("css selector", "#goals tbody tr")]
    assert "(okay-to-go me sig-1-0-eastbound)" in goals
    browser.find_element("id", "back").click()
    assert cycle.text == "3"
    # the map canvas was actually drawn on: some pixel differs from the background colour
    painted = browser.execute_script(
        "const c = document.getElementById('map'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
        "let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] !== 0xcf || d[i+1] !== 0xd8) n++; return n;")
    assert painted > 1000
    # the whole city: the stop sign before i-2-0 (tracebuilder's only one, at 189, -8.5) is drawn red
    browser.find_element("id", "follow").click()
    red = browser.execute_script(
        "const [x, y] = window.icarusReplay.toCanvas(189, -8.5);"
        "return Array.from(document.getElementById('map').getContext('2d')"
        ".getImageData(Math.round(x), Math.round(y), 1, 1).data.slice(0, 3));")
    assert red == [0xb0, 0x00, 0x20]
    errors = [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
    assert errors == []


def test_a_run_outside_the_city_shows_its_world_beliefs_and_solver(blocks_trace, tmp_path, browser):
    page = tmp_path / "blocks.html"
    assert CliRunner().invoke(cli, ["view", str(blocks_trace), "-o", str(page)]).exit_code == 0
    browser.get(page.as_uri())
    assert not browser.find_element("id", "mapbox").is_displayed()      # no map for a classic world
    assert browser.find_element("id", "mind").is_displayed()
    world = [li.text for li in browser.find_elements("css selector", "#world li")]
    assert "(block c xpos 0 ypos 4 width 2 height 2)" in world            # c on a at the start
    beliefs = [li.text for li in browser.find_elements("css selector", "#beliefs li")]
    assert "(on c a) 1.000" in beliefs                                     # (spaces collapse in HTML)
    solver = browser.find_element("id", "solver")
    assert solver.text.startswith("cycle 1: problem stack, depth 2 (root first)")
    for _ in range(2):
        browser.find_element("id", "forward").click()
    assert browser.find_element("id", "cycle").text == "3"
    assert "[4] ((not (on ?_other a)))" in solver.text
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == []
