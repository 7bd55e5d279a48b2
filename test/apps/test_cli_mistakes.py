"""The CLI names a user's mistakes: unknown commands and options with the closest valid one,
`sfgmp help CMD`, exit codes (2 command line, 1 input / file, 3 no collision-free path),
human-sized numbers, one JSON object on every outcome with the values Python's result has,
unknown output formats refused, one rule for input paths."""
import json
import re

import numpy as np
import pytest

import sfgmp

from test_cli_maps import carmen_room


@pytest.fixture(scope="module")
def room_map(run, tmp_path_factory):
    d = tmp_path_factory.mktemp("mistakes")
    log = carmen_room(d / "room.log")
    assert run("convert", log, "-o", d / "room.hds", "-q").code == 0
    assert run("fit", d / "room.hds", "-o", d / "room.hmap", "-q").code == 0
    return d / "room.hmap", d


def one_json(r):
    lines = [line for line in r.out.splitlines() if line.strip()]
    assert len(lines) == 1, f"expected one JSON object on stdout, got {r.out!r} (stderr {r.err!r})"
    return json.loads(lines[0])


@pytest.mark.parametrize("argv, named, suggestion", [
    (["plna"], "unknown command 'plna'", "did you mean 'plan'?"),
    (["Plan", "x.hmap"], "unknown command 'Plan'", "did you mean 'plan'?"),
    (["bogus", "--help"], "unknown command 'bogus'", None),
    (["help", "rendr"], "unknown command 'rendr'", "did you mean 'render'?"),
])
def test_unknown_commands_are_named(run, argv, named, suggestion):
    r = run(*argv)
    assert r.code == 2, r.err
    assert named in r.err
    if suggestion:
        assert suggestion in r.err
    assert r.out == ""


def test_help_and_help_command(run):
    r = run("help")
    assert r.code == 0 and "plan" in r.out and "Exit codes" in r.out
    r = run("help", "plan")
    assert r.code == 0 and "--start" in r.out and "--planner" in r.out
    assert r.out == run("plan", "--help").out


def test_unknown_options_are_named_before_missing_ones(run, room_map):
    hmap, _ = room_map
    r = run("plan", hmap, "--strat", "1,2", "--goal", "4,2")
    assert r.code == 2
    assert "unknown option '--strat'" in r.err and "did you mean '--start'?" in r.err
    assert "required" not in r.err
    r = run("fit", hmap, "-o", "x.hmap", "--gama", "3")
    assert r.code == 2 and "did you mean '--gamma'?" in r.err


def test_init_names_and_files(run, room_map):
    hmap, _ = room_map
    r = run("plan", hmap, "--start", "1,2", "--goal", "4,2", "--init", "corse")
    assert r.code == 2 and "did you mean 'coarse'?" in r.err and "--init" in r.err
    r = run("plan", hmap, "--start", "1,2", "--goal", "4,2", "--init", "no/such/path.csv")
    assert r.code == 1 and "no/such/path.csv" in r.err and "looked for" in r.err


def test_range_messages_have_human_sized_numbers(run, room_map):
    hmap, d = room_map
    r = run("fit", d / "room.hds", "-o", d / "x.hmap", "--gamma", "-1")
    assert r.code == 2 and "--gamma" in r.err and "> 0" in r.err
    assert all(len(n) <= 12 for n in re.findall(r"[-+0-9.e]+", r.err)), r.err


@pytest.mark.parametrize("point", ["x,y", "1,2,3", "nan,1", "1,"])
def test_malformed_points_are_command_line_errors(run, room_map, point):
    hmap, _ = room_map
    r = run("plan", hmap, "--start", point, "--goal", "4,2", "--json")
    assert r.code == 2, r.err
    j = one_json(r)
    assert j["success"] is False and j["status"] == "usage_error" and point in j["error"]


def occupied_point(hmap_path):
    """A point of the map with p >= 0.5, found on a grid."""
    m = sfgmp.load_map(str(hmap_path))
    b = m.bounds
    xs, ys = np.meshgrid(np.linspace(b.lo[0], b.hi[0], 60), np.linspace(b.lo[1], b.hi[1], 60))
    grid = np.c_[xs.ravel(), ys.ravel()]
    p = m.occupancy(grid)
    return m, grid[int(np.argmax(p))]


def test_invalid_start_prints_the_same_json_as_python(run, room_map):
    hmap, _ = room_map
    m, wall = occupied_point(hmap)
    start = f"{float(wall[0])!r},{float(wall[1])!r}"
    r = run("plan", hmap, "--start", start, "--goal", "3,2", "--json", "--seed", "1")
    assert r.code == 1
    j = one_json(r)
    py = sfgmp.plan(m, wall, [3.0, 2.0], seed=1)
    assert j["success"] is False and py.metrics.success is False
    assert j["status"] == py.status.name == "invalid_start"
    assert j["max_occupancy"] == py.metrics.max_occupancy == pytest.approx(m.occupancy(wall))
    assert j["max_occupancy"] >= 0.5
    assert "inside an obstacle" in j["error"]


def test_every_outcome_has_success_and_status(run, room_map):
    hmap, d = room_map
    ok = one_json(run("plan", hmap, "--start", "1,2", "--goal", "4,2", "--json", "--seed", "1"))
    assert ok["success"] is True and "error" not in ok
    py = sfgmp.plan(sfgmp.load_map(str(hmap)), [1.0, 2.0], [4.0, 2.0], seed=1)
    assert ok["status"] == py.status.name
    assert ok["max_occupancy"] == py.metrics.max_occupancy
    assert ok["length"] == py.metrics.length
    fit = one_json(run("fit", d / "room.hds", "-o", d / "y.hmap", "--json", "-q"))
    assert fit["success"] is True and fit["status"] == "ok"
    r = run("plan", d / "missing.hmap", "--start", "1,2", "--goal", "4,2", "--json")
    assert r.code == 1
    j = one_json(r)
    assert j["success"] is False and j["status"] == "error" and "missing.hmap" in j["error"]
    r = run("plan", hmap, "--start", "1,2", "--json")
    assert r.code == 2 and one_json(r)["status"] == "usage_error"


def test_unknown_output_extensions_are_refused(run, room_map):
    hmap, d = room_map
    r = run("convert", d / "room.log", "-o", d / "x.txt")
    assert r.code == 2 and "not a known output format" in r.err and ".hds" in r.err
    assert not (d / "x.txt").exists()
    assert run("fit", d / "room.hds", "-o", d / "x.map").code == 2
    assert run("render", hmap, "-o", d / "x.jpg").code == 2


def test_missing_input_names_every_place_tried(run, room_map, tmp_path):
    r = run("fit", "nowhere/train.hds", "-o", tmp_path / "x.hmap", "--data-dir", tmp_path)
    assert r.code == 1
    assert "nowhere/train.hds" in r.err and str(tmp_path / "nowhere" / "train.hds") in r.err
