"""`icarus plot`, `icarus view` and `icarus render --trace`: files written, sizes, refusals."""

import re
import struct

from click.testing import CliRunner

from icarus.cli import cli
from icarus.inspect.goalseries import goal_series
from icarus.inspect.plot import goal_figure, goal_lines
from icarus.inspect.tracefile import read_trace
from tracebuilder import CRUISE, GO, STOP


def png_size(path):
    """Width and height from the PNG's IHDR chunk (an independent check of what matplotlib wrote)."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def run(*args):
    return CliRunner().invoke(cli, list(map(str, args)))


def test_plot_writes_png_of_requested_size(trace_file, tmp_path):
    out = tmp_path / "goals.png"
    result = run("plot", trace_file, "-o", out, "--size", "800x400")
    assert result.exit_code == 0, result.output
    assert png_size(out) == (800, 400)


def test_plot_with_belief_panel_default_size(trace_file, tmp_path):
    out = tmp_path / "goals.png"
    result = run("plot", trace_file, "-o", out, "--belief", "(emergency me)")
    assert result.exit_code == 0, result.output
    assert png_size(out) == (1000, 500)


def test_one_line_per_goal_instance(trace_file):
    fig = goal_figure(goal_series(read_trace(trace_file).cycles))
    assert goal_lines(fig) == [CRUISE, STOP, GO]


def test_refuses_to_overwrite_without_force(trace_file, tmp_path):
    out = tmp_path / "goals.png"
    out.write_bytes(b"mine")
    result = run("plot", trace_file, "-o", out)
    assert result.exit_code == 2
    assert "exists; pass --force" in result.output
    assert out.read_bytes() == b"mine"
    assert run("plot", trace_file, "-o", out, "--force").exit_code == 0
    assert png_size(out) == (1000, 500)


def test_bad_trace_is_exit_1_without_traceback(tmp_path):
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"type": "cycle", "cycle": 0}\n')
    result = run("view", bad, "-o", tmp_path / "r.html")
    assert result.exit_code == 1
    assert "bad.jsonl:1: the first line must be the header" in result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "r.html").exists()


def test_missing_trace_is_exit_2(tmp_path):
    result = run("plot", tmp_path / "none.jsonl", "-o", tmp_path / "g.png")
    assert result.exit_code == 2 and "cannot read" in result.output


def test_bad_size_is_a_usage_error(trace_file, tmp_path):
    result = run("plot", trace_file, "-o", tmp_path / "g.png", "--size", "big")
    assert result.exit_code == 2 and "WIDTHxHEIGHT" in result.output


def test_view_writes_a_self_contained_page(trace_file, tmp_path):
    out = tmp_path / "replay.html"
    result = run("view", trace_file, "-o", out)
    assert result.exit_code == 0, result.output
    page = out.read_text()
    assert "<canvas" in page and "(okay-to-go me sig-1-0-eastbound)" in page
    # no server, no network: nothing is fetched from anywhere
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", page)
    assert "http://" not in page and "https://" not in page


def test_render_a_recorded_cycle(trace_file, tmp_path):
    out = tmp_path / "frame.png"
    result = run("render", "--trace", trace_file, "--cycle", 4, "--size", "300x300", "-o", out)
    assert result.exit_code == 0, result.output
    assert png_size(out) == (300, 300)
    missing = run("render", "--trace", trace_file, "--cycle", 99, "-o", tmp_path / "f2.png")
    assert missing.exit_code == 1 and "no cycle 99 (it records 0 to 9)" in missing.output


# --- issue 14: formats by suffix, --belief that matches nothing or repeated, traces of no city


def test_plot_and_render_write_the_format_the_suffix_names(trace_file, tmp_path):
    # the magic bytes of each format (SVG is XML with an <svg> element; PDF starts %PDF-)
    svg, pdf = tmp_path / "goals.svg", tmp_path / "goals.PDF"
    assert run("plot", trace_file, "-o", svg).exit_code == 0
    assert svg.read_text().lstrip().startswith("<?xml") and "<svg" in svg.read_text()
    assert run("plot", trace_file, "-o", pdf).exit_code == 0
    assert pdf.read_bytes().startswith(b"%PDF-")
    frame = tmp_path / "frame.svg"
    assert run("render", "--trace", trace_file, "-o", frame).exit_code == 0
    assert "<svg" in frame.read_text()
    refused = run("plot", trace_file, "-o", tmp_path / "goals.gif")
    assert refused.exit_code == 2 and "*.png, *.svg, *.pdf" in refused.output
    assert not (tmp_path / "goals.gif").exists()


def test_a_belief_no_cycle_holds_is_refused_and_beliefs_repeat(trace_file, tmp_path):
    out = tmp_path / "goals.png"
    wrong = run("plot", trace_file, "-o", out, "--belief", "(emergncy me)")
    assert wrong.exit_code == 1 and "--belief (emergncy me): no cycle" in wrong.output
    assert not out.exists()
    # the hand-built trace believes (emergency me) only; a second --belief that matches nothing fails too
    twice = run("plot", trace_file, "-o", out, "--belief", "(emergency me)", "--belief", "(other me)")
    assert twice.exit_code == 1 and "(other me)" in twice.output
    from icarus.inspect.goalseries import belief_series
    cycles = read_trace(trace_file).cycles
    fig = goal_figure(goal_series(cycles), beliefs=[("a", belief_series(cycles, "(emergency me)")),
                                                    ("b", belief_series(cycles, "(EMERGENCY  me)"))])
    assert [line.get_label() for line in fig.axes[1].get_lines()] == ["a", "b"]


def test_a_trace_of_no_city_is_said_so(tmp_path):
    import json
    trace = tmp_path / "blocks.jsonl"
    cycle = {"type": "cycle", "cycle": 1, "goals": [{"goal": "(on a b)", "priority": 1.0}], "actions": [],
             "paths": [], "events": []}
    trace.write_text(json.dumps({"type": "header", "program": "blocks.icr"}) + "\n" + json.dumps(cycle) + "\n")
    drawn = run("render", "--trace", trace, "-o", tmp_path / "f.png")
    assert drawn.exit_code == 1 and "not a run in the city" in drawn.output
    assert not (tmp_path / "f.png").exists()
    viewed = CliRunner().invoke(cli, ["view", str(trace), "-o", str(tmp_path / "r.html")])
    assert viewed.exit_code == 0 and "not a run in the city" in viewed.stderr
    assert "(on a b)" in (tmp_path / "r.html").read_text()
