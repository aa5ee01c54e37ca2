"""icarus.worlds: each classic world changes its percepts as the snapshot's Lisp environment does,
refuses invalid actions with a reason, checks goals against its own state, and generates the same
problem from the same seed. Expected values are worked out by hand from the Lisp files' rules."""

import json

import pytest

from icarus.worlds import WORLDS, WorldError, load_state, make_world, open_world, parse_spec


def act(world, *actions):
    """Execute the actions in one cycle and return that cycle's refusal reasons."""
    for name, *args in actions:
        world.execute(name, tuple(args))
    world.advance()
    return [e["reason"] for e in world.events()]


def percept(world, name):
    return next(a for t, n, a in world.percepts() if n == name)


def test_every_world_is_built_with_its_defaults_and_offers_its_actions_on_one_resource():
    for name in WORLDS:
        world = make_world(name)
        assert world.percepts(), name
        resources = set(world.actions().values())
        assert len(resources) == 1 and len(next(iter(resources))) == 1, name
        json.dumps(world.snapshot())  # JSON-able


# ---------------------------------------------------------------------------- blocksworld


def test_blocksworld_sussman_start_matches_blockenv_initial2():
    world = make_world("blocksworld", "task=1")
    # BlockEnv's initial2*: A (0, 2), B (2, 2), C (0, 4) on A, the marker at x 4, the table 20 wide
    assert world.state() == [["block", "a", "xpos", 0, "ypos", 2, "width", 2, "height", 2],
                             ["block", "c", "xpos", 0, "ypos", 4, "width", 2, "height", 2],
                             ["block", "b", "xpos", 2, "ypos", 2, "width", 2, "height", 2],
                             ["marker", "free", "xpos", 4, "ypos", 0, "width", 0, "height", 0],
                             ["table", "t1", "xpos", 0, "ypos", 0, "width", 20, "height", 2],
                             ["hand", "h1", "status", "empty"]]
    assert world.goals == (("on", "a", "b"), ("on", "b", "c"))
    assert world.holds(("on", "c", "a")) and world.holds(("clear", "c")) and not world.holds(("clear", "a"))


def test_blocksworld_solves_the_sussman_anomaly_with_its_lisp_actions():
    world = make_world("blocksworld", "task=1")
    # c to the table at the free marker (x 4; the marker moves to 6), b onto c, a onto b
    assert act(world, ("*grasp-and-lift", "c")) == []
    assert percept(world, "c")["ypos"] == 100 and percept(world, "h1")["status"] == "c"
    assert act(world, ("*put-down-at-x-y", "c", 4, 2, 2)) == []
    assert percept(world, "c") == {"xpos": 4, "ypos": 2, "width": 2, "height": 2}
    assert percept(world, "free")["xpos"] == 6 and percept(world, "h1")["status"] == "empty"
    assert act(world, ("*grasp-and-lift", "b"), ("*put-down-at-x-y", "b", 4, 4)) == []
    assert act(world, ("*grasp-and-lift", "a"), ("*put-down-at-x-y", "a", 4, 6)) == []
    assert world.satisfied() and world.finished()
    assert world.holds(("ontable", "c", "t1")) and world.holds(("hand-empty",))


def test_blocksworld_refuses_what_the_hand_cannot_do_and_leaves_the_state_alone():
    world = make_world("blocksworld", "a,c/b")
    before = world.state()
    assert act(world, ("*grasp-and-lift", "a")) == ["c is on a"]
    assert act(world, ("*grasp", "c"), ("*grasp", "b")) == ["the hand already holds c"]
    assert act(world, ("*put-down-at-x-y", "c", 2, 2)) == ["c at x 2, y 2 would overlap b"]
    assert act(world, ("*put-down-at-x-y", "c", 8, 6)) == ["c at x 8, y 6 would rest on nothing"]
    assert act(world, ("*ungrasp", "b")) == ["the hand does not hold b (it holds c)"]
    assert act(world, ("*grasp", "z")) == ["`z` is not a block (the blocks: a, c, b)"]
    assert act(world, ("*grasp",)) == ["*grasp takes 1 argument, not 0"]
    assert world.refusals[0]["text"] == "refused (*grasp-and-lift a): c is on a"
    world.execute("*ungrasp", ("c",))
    world.advance()
    assert world.state() == before  # c was grasped in place and released there


def test_goal_literals_with_variables_and_negation():
    world = make_world("blocksworld", "task=2")
    assert world.goals == (("not", ("on", "?any", "a")),)
    assert world.holds(("on", "?x", "a")) and not world.satisfied()
    assert world.holds(("on", "?x", "?x")) is False  # one variable, one value
    with pytest.raises(WorldError, match="knows the predicates"):
        world.holds(("above", "a", "b"))


def test_blocksworld_step_lowers_the_hand_until_it_touches_and_grasps():
    world = make_world("blocksworld-step", "a,b")
    assert percept(world, "h1") == {"xpos": 0, "ypos": 20, "status": "empty", "width": 2}
    assert act(world, ("*grasp", "b")) == ["the hand is at y 20, the top of b at y 6"]
    for _ in range(7):                                      # 20 -> 6 (b's top: a at y 2, b at 4) in steps of 2
        assert act(world, ("*hand-step-down",)) == []
    assert act(world, ("*hand-step-down",)) == ["the hand would run into b"]
    assert act(world, ("*grasp", "b"), ("*hand-step-up", 4), ("*hand-step-right",)) == []
    assert percept(world, "b") == {"xpos": 2, "ypos": 8, "width": 2, "height": 2}
    for _ in range(3):                                      # b's bottom 8 -> 2, the table's top
        assert act(world, ("*hand-step-down",)) == []
    assert act(world, ("*hand-step-down",)) == ["b would go into the table"]
    assert act(world, ("*ungrasp", "b")) == []
    assert world.holds(("ontable", "b", "t1")) and world.holds(("clear", "a"))


# ---------------------------------------------------------------------------- tower of hanoi


def hanoi_moves(n, source, target, spare):
    if n:
        yield from hanoi_moves(n - 1, source, spare, target)
        yield (f"disk{n}", source, target)
        yield from hanoi_moves(n - 1, spare, target, source)


@pytest.mark.parametrize("disks", [3, 4, 5])
def test_tower_of_hanoi_is_solved_in_two_to_the_n_minus_one_moves(disks):
    world = make_world("tower-of-hanoi", {"disks": disks})
    assert percept(world, f"disk{disks}") == {"xpos": 10, "ypos": 1, "width": 2 * disks, "height": 1}
    for move in hanoi_moves(disks, "pega", "pegc", "pegb"):
        assert act(world, ("*move", *move)) == []
        assert not world.finished() or move[0] == "disk1"
    assert len(world.history) == 2 ** disks - 1 and world.satisfied()
    assert percept(world, "disk1") == {"xpos": 30, "ypos": disks, "width": 2, "height": 1}


def test_tower_of_hanoi_refuses_illegal_moves_as_tohenv_warns():
    world = make_world("tower-of-hanoi", "3")
    assert act(world, ("*move", "disk2", "pega", "pegc")) == ["disk2 is not the top disk of pega (disk1 is)"]
    assert act(world, ("*move", "disk1", "pega", "pegc"), ("*move", "disk2", "pega", "pegc")) == [
        "disk2 is too large to move onto disk1 of pegc"]
    assert act(world, ("*move", "disk1", "pegb", "pega")) == ["disk1 is not the top disk of pegb (disk1 is on pegc)"]
    assert act(world, ("*move", "disk1", "pegc", "pegd")) == ["to `pegd` is not a peg (the pegs: pega, pegb, pegc)"]
    assert world.holds(("on-peg", "disk1", "pegc")) and world.holds(("on-disk", "disk2", "disk3"))


# ---------------------------------------------------------------------------- subtraction


def test_subtraction_columns_are_subenvs_and_2005_minus_237_borrows_across_two_zeros():
    world = make_world("subtraction", "task=5")
    # subenv's columns5*: 2005 - 237, c4 has no bottom digit
    assert world.state()[3] == ["column", "c4", "xpos", 4, "top", 2, "bottom", None, "below", None, "decremented", None]
    assert act(world, ("*find-diff", "c1")) == ["the top of c1 (5) is less than its bottom (7); borrow first"]
    steps = [("*sub-one", "c4"), ("*add-ten", "c3"), ("*sub-one", "c3"), ("*add-ten", "c2"),
             ("*sub-one", "c2"), ("*add-ten", "c1")]
    assert act(world, *steps) == []
    assert [percept(world, c)["top"] for c in ("c1", "c2", "c3", "c4")] == [15, 9, 9, 1]
    assert act(world, ("*sub-one", "c2")) == ["c2 was already decremented"]
    assert act(world, *[("*find-diff", c) for c in ("c1", "c2", "c3", "c4")]) == []
    assert world.answer() == 1768 and world.satisfied() and world.describe() == "2005 - 237 = 1768"


def test_subtraction_refuses_taking_one_from_a_zero():
    world = make_world("subtraction", "40-17")
    assert act(world, ("*sub-one", "c1")) == ["the top of c1 is not positive"]
    assert world.holds(("unprocessed", "c1")) and not world.holds(("decremented", "c1"))


# ---------------------------------------------------------------------------- generators


def test_gripper_generator_starts_everything_in_room01_and_asks_for_every_other_room():
    world = make_world("gripper", "rooms=3,balls=2,grippers=2")
    assert world.state() == [["room", "room01"], ["room", "room02"], ["room", "room03"],
                             ["robot", "robot01", "at", "room01"],
                             ["ball", "ball01", "in", "room01"], ["ball", "ball02", "in", "room01"],
                             ["gripper", "gripper01", "attached-to", "robot01", "holding", None],
                             ["gripper", "gripper02", "attached-to", "robot01", "holding", None]]
    assert world.goals == (("moved-objects", "room01", "room02"), ("moved-objects", "room01", "room03"))
    assert act(world, ("*pick-up", "ball01", "gripper01"), ("*pick-up", "ball02", "gripper02"),
               ("*move", "robot01", "room02"), ("*drop", "ball01", "room02", "gripper01"),
               ("*move", "robot01", "room03")) == []
    assert percept(world, "ball02") == {"in": None} and world.holds(("holding", "gripper02", "ball02"))
    assert act(world, ("*drop", "ball02", "room02", "gripper02")) == ["gripper02 is in room03, not room02"]
    assert act(world, ("*drop", "ball02", "room03", "gripper02")) == []
    assert world.satisfied()


def test_gripper_spreads_the_grippers_over_the_robots_by_seed():
    worlds = [make_world("gripper", {"robots": 2, "grippers": 3, "seed": s}) for s in range(6)]
    owners = [tuple(a["attached-to"] for t, _, a in w.percepts() if t == "gripper") for w in worlds]
    assert all(len(o) == 3 and set(o) == {"robot01", "robot02"} for o in owners)
    assert len(set(owners)) == 2  # 2 + 1 or 1 + 2, depending on the seed
    assert make_world("gripper", "robots=2,grippers=3,seed=4").state() == worlds[4].state()


def test_logistics_generator_is_deterministic_and_its_goals_move_every_package():
    a = make_world("logistics", "cities=3,packages=4,seed=7")
    b = make_world("logistics", "cities=3,packages=4,seed=7")
    assert a.state() == b.state() and a.goals == b.goals
    assert any(make_world("logistics", f"cities=3,packages=4,seed={s}").goals != a.goals for s in range(1, 5))
    types = [t for t, _, _ in a.percepts()]
    assert types.count("location") == 6 and types.count("truck") == 3 and types.count("airplane") == 1
    assert sorted(g[1] for g in a.goals) == ["package01", "package02", "package03", "package04"]
    for _, package, target in a.goals:
        assert percept(a, package)["at"] != target
    with pytest.raises(WorldError, match="cannot exceed"):
        make_world("logistics", "packages=1,goals=2")


def test_logistics_actions_keep_trucks_in_their_city_and_planes_at_airports():
    state = [["location", "loc01", "type", "other", "city", "city01"],
             ["location", "loc02", "type", "airport", "city", "city01"],
             ["location", "loc03", "type", "airport", "city", "city02"],
             ["truck", "truck01", "at", "loc01"], ["airplane", "airplane01", "at", "loc02"],
             ["package", "package01", "at", "loc01", "inside", None]]
    world = make_world("logistics", state=state)
    assert world.goals == ()
    assert act(world, ("*drive", "truck01", "loc03")) == [
        "loc03 is in city02, truck01 in city01: trucks stay in their city"]
    assert act(world, ("*fly", "airplane01", "loc01")) == ["loc01 is not an airport"]
    assert act(world, ("*load-package", "package01", "truck01"), ("*drive", "truck01", "loc02"),
               ("*unload-package", "package01", "loc02"), ("*load-package", "package01", "airplane01"),
               ("*fly", "airplane01", "loc03"), ("*unload-package", "package01", "loc03")) == []
    assert percept(world, "package01") == {"at": "loc03", "inside": None}
    assert world.holds(("package-at", "package01", "loc03"))


def test_depots_generator_stacks_crates_on_pallets_and_pairs_crates_of_different_depots():
    world = make_world("depots", "crates=4,goals=2,seed=1")
    crates = {n: a for t, n, a in world.percepts() if t == "crate"}
    assert len(crates) == 4 and all(a["xpos"] == 0 and (a["ypos"] - 2) % 4 == 0 for a in crates.values())
    for _, first, second in world.goals:
        assert crates[first]["at"] != crates[second]["at"]
    assert len({c for g in world.goals for c in g[1:]}) == 4
    pallets = [a for t, _, a in world.percepts() if t == "pallet"]
    assert len(pallets) == 4 and sorted(p["xpos"] for p in pallets) == [0, 0, 6, 6]
    assert world.state() == make_world("depots", "crates=4,goals=2,seed=1").state()


def test_depots_carries_a_crate_to_another_depot_and_stacks_it():
    state = [["depot", "depot01"], ["depot", "depot02"], ["truck", "truck01", "at", "depot01"],
             ["hoist", "hoist01", "status", None, "at", "depot01"], ["hoist", "hoist02", "status", "nil", "at", "depot02"],
             ["pallet", "pallet01", "xpos", 0, "ypos", 0, "width", 4, "height", 2, "at", "depot01"],
             ["pallet", "pallet02", "xpos", 0, "ypos", 0, "width", 4, "height", 2, "at", "depot02"],
             ["crate", "crate01", "xpos", 0, "ypos", 2, "width", 4, "height", 4, "at", "depot01", "inside", None],
             ["crate", "crate02", "xpos", 0, "ypos", 2, "width", 4, "height", 4, "at", "depot02", "inside", None]]
    world = make_world("depots", state=state)
    assert act(world, ("*grasp-and-lift", "hoist02", "crate01")) == ["crate01 is at depot01, hoist02 at depot02"]
    assert act(world, ("*grasp-and-lift", "hoist01", "crate01"), ("*load-crate", "hoist01", "crate01", "truck01"),
               ("*drive", "truck01", "depot02")) == []
    assert percept(world, "crate01") == {"xpos": -1, "ypos": -1, "width": 4, "height": 4, "at": "depot02",
                                         "inside": "truck01"}
    assert act(world, ("*unload-crate", "hoist02", "crate01"), ("*put-down-at-x-y", "hoist02", "crate01", 0, 2)) == [
        "crate02 is already on pallet02"]
    assert act(world, ("*put-down-at-x-y", "hoist02", "crate01", 0, 6)) == []
    assert world.holds(("on", "crate01", "crate02")) and world.holds(("clear", "crate01"))


# ---------------------------------------------------------------------------- tiles, five puzzle, pegs


def test_tiles_layout_is_tilesenvs_state1_and_any_tile_moves_into_the_blank():
    world = make_world("tiles")
    assert {n: a["xpos"] for t, n, a in world.percepts() if t != "square"} == {"a": 4, "b": 1, "c": 2, "x": 3}
    assert act(world, ("*move", "a", "s1", "s3")) == ["the tile a is not on square s1"]
    assert act(world, ("*move", "a", "s4", "s2")) == ["the to square s2 is not blank"]
    assert act(world, ("*move", "a", "s4", "s3"), ("*move", "b", "s1", "s4"), ("*move", "a", "s3", "s1"),
               ("*move", "c", "s2", "s3"), ("*move", "b", "s4", "s2"), ("*move", "c", "s3", "s4"),
               ("*move", "c", "s4", "s3")) == []
    assert world.satisfied() and world.holds(("clear", "s4"))


def test_tile_sliding_swaps_the_blank_with_a_neighbour_only():
    world = make_world("tile-sliding")
    assert percept(world, "c11") == {"row": 1, "col": 1, "right": "c12", "left": None, "up": None, "down": "c21"}
    assert percept(world, "t5") == {"position": "c21", "number": 5}
    assert act(world, ("*move-blank", "c22")) == ["the blank's cell c11 is not a neighbor of the to-cell c22"]
    assert act(world, ("*move-blank", "c12")) == []
    assert world.layout() == "2_1/543" and world.holds(("blank", "c12")) and world.holds(("on", "t2", "c11"))


def test_tile_sliding_default_problem_is_reachable_and_checked_by_the_world():
    # a breadth-first search over the 360 reachable layouts of the 2 x 3 board finds the goal 20 moves away
    from collections import deque
    world = make_world("tile-sliding")
    start, seen = world.layout(), {}
    queue, seen[start] = deque([start]), None
    while queue:
        layout = queue.popleft()
        if layout == "12_/345":
            break
        probe = make_world("tile-sliding", {"layout": layout})
        blank = percept(probe, "x")["position"]
        for direction in ("right", "left", "up", "down"):
            cell = percept(probe, blank)[direction]
            if cell:
                step = make_world("tile-sliding", {"layout": layout})
                act(step, ("*move-blank", cell))
                if step.layout() not in seen:
                    seen[step.layout()] = (layout, cell)
                    queue.append(step.layout())
    path, layout = [], "12_/345"
    while seen[layout] is not None:
        layout, cell = seen[layout]
        path.append(cell)
    assert len(path) == 20
    assert act(world, *[("*move-blank", c) for c in reversed(path)]) == [] and world.satisfied()


def test_peg_solitaire_jumps_as_pegenv_and_counts_pegs():
    world = make_world("peg-solitaire")
    assert percept(world, "c12") == {"peg?": None, "row": 1, "col": 2}
    assert world.holds(("pegs-left", 15))
    assert act(world, ("*jump-up", "c32", "c22", "c12")) == []
    assert [percept(world, c)["peg?"] for c in ("c32", "c22", "c12")] == [None, None, True]
    assert act(world, ("*jump-left", "c13", "c12", "c11")) == ["TO cell c11 is not empty"]
    assert act(world, ("*jump-down", "c12", "c22", "c32")) == ["OVER cell c22 does not have a peg"]
    assert act(world, ("*jump-right", "c31", "c32", "c33")) == ["OVER cell c32 does not have a peg"]
    assert act(world, ("*jump-left", "c34", "c33", "c32")) == []
    assert act(world, ("*jump-up", "c41", "c31", "c21")) == ["TO cell c21 is not empty"]
    assert act(world, ("*jump-up", "c42", "c33", "c24")) == ["OVER cell c33 does not have a peg"]
    assert world.holds(("pegs-left", 13)) and world.holds(("hole", "c33"))


# ---------------------------------------------------------------------------- specs and state files


@pytest.mark.parametrize("spec, parsed", [
    ("tower-of-hanoi:5", ("tower-of-hanoi", {"disks": "5"})),
    ("Gripper:balls=4, seed=2", ("gripper", {"balls": "4", "seed": "2"})),
    ("blocksworld:towers=a,c/b", ("blocksworld", {"towers": "a,c/b"})),
    ("blocksworld:a,c/b", ("blocksworld", {"towers": "a,c/b"})),
    ("subtraction", ("subtraction", {})),
])
def test_specs_are_read(spec, parsed):
    assert parse_spec(spec) == parsed


@pytest.mark.parametrize("spec, message", [
    ("chess", "unknown world `chess`; the worlds are blocksworld, blocksworld-step, tower-of-hanoi"),
    ("tower-of-hanoi:disks=12", "`disks` must be 1 to 9, not 12"),
    ("tower-of-hanoi:pegs=4", "tower-of-hanoi has no argument `pegs`; tower-of-hanoi takes disks (an integer"),
    ("gripper:balls=many", "gripper: `balls` must be an integer, not `many`"),
    ("gripper:3", "gripper: cannot read `3`: expected key=value"),
    ("gripper:rooms=1", "`rooms` must be at least 2, not 1"),
    ("depots:crates=1", "`crates (two per goal)` must be at least 2, not 1"),
    ("blocksworld:a,,b", "cannot read the towers `a,,b`"),
    ("tiles:ab", "cannot read the layout `ab`"),
    ("tile-sliding:goal=12_/354/", "cannot read the layout"),
    ("peg-solitaire:board=oxo", "cannot read the board `oxo`"),
    ("subtraction:task=9", "`task` must be one of 1-5"),
])
def test_bad_specs_name_what_is_allowed(spec, message):
    with pytest.raises(WorldError, match=None) as error:
        open_world(spec)
    assert message in str(error.value)


def test_generator_seed_comes_from_the_caller_unless_the_arguments_give_one():
    assert open_world("logistics:cities=3", seed=5).state() == open_world("logistics:cities=3,seed=5").state()
    assert open_world("logistics:cities=3,seed=5", seed=9).args["seed"] == 5


def test_a_state_file_round_trips_through_snapshot(tmp_path):
    world = make_world("tower-of-hanoi", "2")
    act(world, ("*move", "disk1", "pega", "pegb"))
    path = tmp_path / "state.json"
    path.write_text(json.dumps(world.snapshot()["state"]))
    again = make_world("tower-of-hanoi", state=load_state(path))
    assert again.state() == world.state() and again.goals == ()


@pytest.mark.parametrize("state, message", [
    ({"block": "a"}, "a state is a JSON list of percepts"),
    ([["block", "a", "xpos", 0, "ypos"]], 'entry 1 (["block", "a", "xpos", 0, "ypos"]): the attribute `ypos` has no value'),
    ([["block"]], "entry 1 ([\"block\"]): a percept is a list [type, name, attribute, value, ...]"),
    ([["hand", "h1", "status", "empty"], ["blok", "a"]], "entry 2 (`blok a`): blocksworld has no percept type `blok`; "
                                                         "its types are block, table, marker, hand"),
    ([["block", "a", "xpos", 0, "ypos", 2, "width", 2]], "entry 1 (`block a`): the attribute `height` is missing"),
    ([["block", "a", "xpos", "left", "ypos", 2, "width", 2, "height", 2]], "entry 1 (`block a`): `xpos` must be a number, not `left`"),
    ([["block", "a", "xpos", 0, "ypos", 2, "width", 2, "height", 2, "xpos", 1]], "the attribute `xpos` is given twice"),
    ([["block", "a", "xpos", 0, "ypos", 2, "width", 2, "height", 2], ["block", "A", "xpos", 2, "ypos", 2, "width", 2, "height", 2]],
     "entry 2: the name `a` is used twice"),
    ([["table", "t1", "xpos", 0, "ypos", 0, "width", 20, "height", 2]], "blocksworld needs exactly one hand percept, not 0"),
])
def test_bad_states_name_the_entry_and_the_problem(state, message):
    with pytest.raises(WorldError) as error:
        make_world("blocksworld", state=state)
    assert message in str(error.value)


def test_a_state_and_arguments_exclude_each_other(tmp_path):
    with pytest.raises(WorldError, match="either arguments"):
        make_world("tower-of-hanoi", "disks=3", state=[["peg", "pega", "xpos", 10, "ypos", 0, "width", 1,
                                                         "height", 1, "pegheight", 5]])
    bad = tmp_path / "bad.json"
    bad.write_text("[[\"peg\",")
    with pytest.raises(WorldError, match=r"bad.json:1:\d+: not JSON"):
        load_state(bad)
