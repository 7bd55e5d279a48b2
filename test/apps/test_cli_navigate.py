"""`sfgmp navigate`: MRPT's reactive navigator on a simulated robot in a room, JSON keys, the
navigation log, exit codes and errors."""
import subprocess

import pytest

from conftest import Result
from test_cli_maps import carmen_room


@pytest.fixture(scope="module")
def run_in(cli):
    """Runs the CLI in a given working directory: MRPT 2.5.8 writes its PTG collision-grid
    caches (ReacNavGrid_*.dat.gz) into the working directory, which must not be the checkout."""
    def _run(cwd, *args, timeout=300):
        return Result(subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True,
                                     timeout=timeout, stdin=subprocess.DEVNULL, cwd=cwd))
    return _run


@pytest.fixture(scope="module")
def room_map(run, tmp_path_factory):
    d = tmp_path_factory.mktemp("nav")
    log = carmen_room(d / "room.log")
    assert run("convert", log, "-o", d / "room.hds", "-q").code == 0
    assert run("fit", d / "room.hds", "-o", d / "room.hmap", "-q").code == 0
    return d / "room.hmap", d


def test_navigate_reaches_the_goal_and_writes_its_outputs(run_in, room_map):
    hmap, d = room_map
    r = run_in(d, "navigate", hmap, "--start", "1.5,2,0", "--goal", "4.5,2.2", "--json", "-q",
            "--png", d / "nav.png", "--navlog", d / "nav.reactivenavlog")
    assert r.code == 0, r.err
    j = r.json()
    for key in ("reached", "collisions", "max_occupancy", "sim_seconds", "path_length", "replans"):
        assert key in j
    assert j["reached"] is True
    assert j["collisions"] == 0
    assert 0 <= j["max_occupancy"] < 0.5
    assert j["path_length"] >= 3.0 - 0.35  # at least the straight line, less the tolerance
    assert j["sim_seconds"] > 0
    assert (d / "nav.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (d / "nav.reactivenavlog").stat().st_size > 1000
    assert not list(d.glob(".*tmp-navlog*"))  # MRPT's log directory was cleaned up


def test_navigate_bad_input(run_in, room_map):
    hmap, d = room_map
    r = run_in(d, "navigate", hmap, "--start", "-20,2", "--goal", "4.5,2")
    assert r.code == 1 and "outside" in r.err
    r = run_in(d, "navigate", hmap, "--start", "1,2,0,4", "--goal", "4.5,2")
    assert r.code == 2 and "--start" in r.err
    r = run_in(d, "navigate", hmap, "--start", "1,2", "--goal", "4.5,2", "--config",
               "/nonexistent.ini")
    assert r.code == 1 and "nonexistent.ini" in r.err
    # NavigationOptions from its table: every field is an option, a bad value names its flag.
    r = run_in(d, "navigate", hmap, "--start", "1,2", "--goal", "4.5,2", "--laser-beams", "1")
    assert r.code == 2 and "--laser-beams" in r.err and "must be >= 2, got 1" in r.err, r.err
    r = run_in(d, "navigate", "--help")
    assert r.code == 0 and "--goal-tolerance" in r.out and "--stall-seconds" in r.out
