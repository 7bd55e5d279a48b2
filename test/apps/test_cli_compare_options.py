"""`sfgmp compare` takes the nested fields of ComparisonOptions from its option table
(--sfgmp.*, --rkhs.*, --ompl.*, --coarse.*, --metrics.*): a given value reaches the planner, a
bad one exits 2 naming its flag, and the fields the command sets itself are not offered twice."""
import json

import numpy as np
import pytest


@pytest.fixture(scope="module")
def disc_map(run, tmp_path_factory):
    """A 6 x 6 m room with a disc of radius 1 at its centre, fitted as a Hilbert map."""
    d = tmp_path_factory.mktemp("disc")
    rng = np.random.default_rng(1)
    a = rng.uniform(0, 2 * np.pi, 800)
    wall = np.c_[3 + np.cos(a), 3 + np.sin(a)]
    free = rng.uniform(0, 6, (4000, 2))
    free = free[np.linalg.norm(free - 3, axis=1) > 1.2]
    x = np.vstack([wall, free])
    y = np.r_[np.ones(len(wall)), np.zeros(len(free))]
    np.savetxt(d / "disc.csv", np.c_[x, y], delimiter=",", header="x,y,label", comments="",
               fmt="%.5f")
    r = run("fit", d / "disc.csv", "-o", d / "disc.hmap", "--spacing", "0.2", "--gamma", "20",
            "-q")
    assert r.code == 0, r.err
    return d / "disc.hmap"


def test_nested_options_reach_the_planner(run, disc_map, tmp_path):
    r = run("compare", disc_map, "--start", "0.5,3.2", "--goal", "5.5,2.8", "--planners", "sfgmp",
            "--reps", "1", "--sfgmp.max-iterations", "3", "--init", "straight", "--out",
            tmp_path / "cmp", "--json", "-q")
    assert r.code == 0, r.err
    figures = json.loads((tmp_path / "cmp" / "figures.json").read_text())
    traces = figures["pairs"][0]["planners"]["sfgmp"]["max_occupancy_traces"]
    assert len(traces) == 1 and 1 <= len(traces[0]) <= 3


def test_bad_nested_value_names_its_flag(run, disc_map):
    r = run("compare", disc_map, "--start", "0.5,3.2", "--goal", "5.5,2.8", "--planners", "sfgmp",
            "--sfgmp.batch-size", "0")
    assert r.code == 2, r.err
    assert "--sfgmp.batch-size" in r.err and "must be >= 1, got 0" in r.err
    r = run("compare", disc_map, "--start", "0.5,3.2", "--goal", "5.5,2.8",
            "--metrics.success-threshold", "x")
    assert r.code == 2 and "--metrics.success-threshold" in r.err, r.err


def test_help_lists_the_table_without_the_commands_own_fields(run):
    r = run("compare", "--help")
    assert r.code == 0
    assert "--sfgmp.batch-size" in r.out and "--rkhs.step-size" in r.out
    assert "--ompl.valid-threshold" in r.out and "--coarse.time-budget" in r.out
    for own in ("--repetitions", "--sfgmp.init", "--sfgmp.seed", "--ompl.time-budget",
                "--ompl.seed"):
        assert own not in r.out, own
