"""The drawing primitives and the packed replay data."""

import json

import pytest

from icarus.inspect.render import car_outline
from icarus.inspect.replay import replay_data, replay_html
from icarus.inspect.render import STOP_RADIUS, frame_figure
from icarus.inspect.scene import dynamic_scene, signal_positions, static_scene, stop_sign_positions
from icarus.inspect.tracefile import read_trace
from tracebuilder import GO, MAP


def test_car_outline_faces_its_compass_heading():
    east = car_outline(0.0, 0.0, 90.0)             # long axis along x
    xs, ys = [p[0] for p in east], [p[1] for p in east]
    assert max(xs) == pytest.approx(2.3) and max(ys) == pytest.approx(0.95)
    north = car_outline(10.0, 0.0, 0.0)            # long axis along y
    assert max(p[1] for p in north) == pytest.approx(2.3)
    assert max(p[0] for p in north) == pytest.approx(10.95)


def test_static_scene_roads_cover_segments_and_boxes():
    scene = static_scene(MAP)
    assert [7.0, -7.0, 93.0, 7.0] in scene["roads"]            # segment widened by the half-width
    assert [93.0, -7.0, 107.0, 7.0] in scene["roads"]          # the i-1-0 box
    assert scene["lines"] == [[7.0, 0.0, 93.0, 0.0, 1], [7.0, -3.5, 93.0, -3.5, 0]]


def test_signal_stands_before_the_box_on_the_right():
    # eastbound traffic comes from the west: left of x = 100 - 7, right-hand side is south (y < 0)
    x, y = signal_positions(MAP)["i-1-0/east"]
    assert x < 93.0 and y < 0
    x, y = signal_positions(MAP)["i-1-0/north"]               # northbound: below, to the east
    assert y < -7.0 and x > 100.0
    assert not any(k.startswith("i-0-0") for k in signal_positions(MAP))   # uncontrolled


def test_dynamic_scene_accepts_lists_and_columns():
    rows = dynamic_scene({"self": {"x": 1.234, "y": 2, "heading": 45.6},
                          "cars": {"x": [1, 2], "y": [3, 4], "heading": [0, 90]},
                          "pedestrians": [{"x": 5, "y": 6, "alive": False}],
                          "signals": {"sig-3-4-northbound": "yellow", "sig-0-0-eastbound": "blue"}})
    assert rows["agent"] == [1.2, 2.0, 46.0]
    assert rows["cars"] == [[1.0, 3.0, 0.0, 0], [2.0, 4.0, 90.0, 0]]
    assert rows["pedestrians"] == [[5.0, 6.0, 0]]
    assert rows["signals"] == {"i-3-4/north": "yellow"}           # unknown colour dropped
    axes = dynamic_scene({"signals": {"i-1-0": {"east-west": "green", "north-south": "red"}},
                          "pedestrians": {"x": [1, 2], "y": [1, 2], "alive": [True, True], "visible": [True, False]}})
    assert axes["signals"] == {"i-1-0/east": "green", "i-1-0/west": "green",
                               "i-1-0/north": "red", "i-1-0/south": "red"}
    assert axes["pedestrians"] == [[1.0, 1.0, 1]]                # hidden ones are not drawn
    assert dynamic_scene(None) == {"agent": None, "cars": [], "pedestrians": [], "signals": {}}


def test_replay_data_is_compact_and_indexed(trace_file):
    data = replay_data(read_trace(trace_file))
    keys = [s[2] for s in data["signals"]]
    east = keys.index("i-1-0/east")
    assert [f["sig"][east] for f in data["frames"]] == ["r"] * 6 + ["g"] * 4
    go = data["goals"].index(GO)
    frame6 = data["frames"][6]
    assert [g[1] for g in frame6["g"] if g[0] == go] == [1.4]
    assert frame6["act"] == [["(*gas 30)", data["goals"].index("(cruising me)")]]
    assert data["frames"][3]["ev"] == ["level level=8"]


def test_replay_html_embeds_data_safely(trace_file):
    trace = read_trace(trace_file)
    trace.header["program"] = "</script><b>x"                 # must not end the data element
    page = replay_html(trace)
    start = page.index('id="trace-data">') + len('id="trace-data">')
    payload = page[start:page.index("</script>", start)]
    assert json.loads(payload)["meta"]["program"] == "</script><b>x"
    assert "<title>icarus replay: &lt;/script&gt;&lt;b&gt;x" in page


def test_stop_signs_stand_on_each_approach_that_has_a_road():
    # i-2-0 (x = 200) is the only stop-controlled intersection, reached only by oak-street-2 from
    # the west: one sign, for eastbound traffic, 7 + 4 = 11 m before the centre and 7 + 1.5 = 8.5 m
    # to its right (south), on the sidewalk
    assert stop_sign_positions(MAP) == [[189.0, -8.5, "i-2-0/east"]]
    assert static_scene(MAP)["stops"] == [[189.0, -8.5, "i-2-0/east"]]
    import sim
    real = sim.load_scenario("default", seed=0).map_data()
    stops = [n["name"] for n in real["intersections"] if n["control"] == "stop"]
    signs = stop_sign_positions(real)
    assert {key.split("/")[0] for _, _, key in signs} == set(stops)
    # an intersection on the city's southern edge (row 0) has no road arriving northbound
    edge = sorted(key.split("/")[1] for _, _, key in signs if key.startswith("i-2-0/"))
    assert edge == ["east", "south", "west"]


def test_render_draws_each_stop_sign_as_an_octagon():
    from matplotlib.patches import RegularPolygon
    fig = frame_figure(static_scene(MAP), dynamic_scene(None), signal_positions(MAP), size=(300, 300))
    octagons = [p for p in fig.axes[0].patches if isinstance(p, RegularPolygon)]
    assert len(octagons) == 1
    assert octagons[0].numvertices == 8 and octagons[0].radius == STOP_RADIUS
    assert tuple(octagons[0].xy) == (189.0, -8.5)


def test_replay_data_carries_the_stop_signs(trace_file):
    assert replay_data(read_trace(trace_file))["map"]["stops"] == [[189.0, -8.5, "i-2-0/east"]]


def test_frames_label_the_objects_the_current_goals_name(trace_file):
    from icarus.inspect.replay import replay_data
    trace = read_trace(trace_file)
    # tracebuilder: (okay-to-go me sig-1-0-eastbound) is a goal at cycles 3..8; that signal stands at
    # signal_positions' "i-1-0/east"; car0 is named by no goal
    from icarus.inspect.scene import signal_positions
    x, y = signal_positions(trace.map)["i-1-0/east"]
    frames = {f["c"]: f for f in replay_data(trace)["frames"]}
    assert frames[4]["lab"] == [[round(x, 1), round(y, 1), "sig-1-0-eastbound"]]
    assert frames[0]["lab"] == []
    # a goal naming the car labels the car at its position in that cycle's world
    cycle = dict(trace.cycles[2])
    cycle["goals"] = [*cycle["goals"], {"goal": "(clear me car0)", "priority": 5.0, "status": "nominated"}]
    from icarus.inspect.replay import goal_labels
    car = cycle["world"]["cars"][0]
    assert goal_labels(cycle, {}) == [[round(car["x"], 1), round(car["y"], 1), "car0"]]
    # rows without a name are named by position, as the simulator names them (car1 is row 0)
    unnamed = {"goals": [{"goal": "(clear me car2)"}], "world": {"cars": {"x": [1.0, 2.0], "y": [3.0, 4.0]}}}
    assert goal_labels(unnamed, {}) == [[2.0, 4.0, "car2"]]
