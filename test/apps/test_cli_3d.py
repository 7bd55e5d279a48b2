"""3D end to end through the CLI: a labelled 3D room with a box -> fit -> export to an OctoMap
(.bt) -> convert that tree back -> fit -> eval -> plan a ball robot (--radius, --png) -> compare
against OMPL with the figure data (the slice at the start's height)."""
import json

import numpy as np
import pytest


def room_csv(path, seed=4):
    """A 4 x 3 x 2 m room: box [1.5, 2.5] x [1, 2] x [0, 1.6] occupied (points on its surface),
    free points everywhere else at least 5 cm outside it."""
    rng = np.random.default_rng(seed)
    lo, hi = np.array([1.5, 1.0, 0.0]), np.array([2.5, 2.0, 1.6])
    surface = rng.uniform(lo, hi, size=(6000, 3))
    axis = rng.integers(0, 3, size=len(surface))
    side = rng.integers(0, 2, size=len(surface))
    surface[np.arange(len(surface)), axis] = np.where(side == 1, hi[axis], lo[axis])
    free = rng.uniform([0, 0, 0], [4, 3, 2], size=(20000, 3))
    outside = np.any((free < lo - 0.05) | (free > hi + 0.05), axis=1)
    free = free[outside]
    x = np.vstack([surface, free])
    y = np.r_[np.ones(len(surface)), np.zeros(len(free))]
    np.savetxt(path, np.c_[x, y], delimiter=",", header="x,y,z,label", comments="", fmt="%.5f")


@pytest.fixture(scope="module")
def room3d(run, tmp_path_factory):
    d = tmp_path_factory.mktemp("room3d")
    room_csv(d / "room.csv")
    r = run("fit", d / "room.csv", "-o", d / "room.hmap", "--spacing", "0.2", "--gamma", "15",
            "--epochs", "4", "--json", "-q")
    assert r.code == 0, r.err
    return d


def test_export_convert_fit_eval_plan_compare(run, room3d, tmp_path):
    d = room3d
    r = run("export", d / "room.hmap", "-o", tmp_path / "room.bt", "--resolution", "0.1",
            "--unknown-band", "0.05", "--json")
    assert r.code == 0, r.err
    e = r.json()
    assert e["format"] == "bt" and e["resolution"] == 0.1
    assert e["occupied_leaves"] > 0 and e["free_leaves"] > 0
    assert e["grid_leaves"] == e["occupied_leaves"] + e["free_leaves"] + e["unknown_leaves"]

    # The exported tree is an OctoMap like any other: it converts back into labelled points.
    r = run("convert", tmp_path / "room.bt", "-o", tmp_path / "tree.hds", "--json", "-q")
    assert r.code == 0, r.err
    c = r.json()
    assert c["dimension"] == 3 and c["n_occupied"] > 0
    # OctomapImportOptions from its table: --tree.crop (an optional box) keeps what is inside.
    r = run("convert", tmp_path / "room.bt", "-o", tmp_path / "crop.csv", "--tree.crop",
            "0,0,0;2,3,1", "--json", "-q")
    assert r.code == 0, r.err
    cropped = np.loadtxt(tmp_path / "crop.csv", delimiter=",", comments="#", skiprows=2)
    assert 0 < len(cropped) < c["n_points"]
    assert np.all((cropped[:, :3] >= 0) & (cropped[:, :3] <= [2, 3, 1]))
    r = run("convert", tmp_path / "room.bt", "-o", tmp_path / "bad.csv", "--tree.crop",
            "0,0,0;2,-3,1")
    assert r.code == 2 and "--tree.crop" in r.err and "lo <= hi" in r.err, r.err
    r = run("convert", tmp_path / "room.bt", "-o", tmp_path / "bad.csv", "--graph.free-margin",
            "0.1")
    assert r.code == 2 and "--graph.free-margin" in r.err and "does not apply" in r.err, r.err
    r = run("convert", tmp_path / "room.bt", "-o", tmp_path / "bad.csv", "--surface-free-depth",
            "0.2")
    assert r.code == 2 and "--surface-free-depth" in r.err and "does not apply" in r.err, r.err
    r = run("fit", tmp_path / "tree.hds", "-o", tmp_path / "tree.hmap", "--spacing", "0.2",
            "--gamma", "15", "--json", "-q")
    assert r.code == 0, r.err
    # The map refitted from the tree still separates the room's own points.
    r = run("eval", tmp_path / "tree.hmap", d / "room.csv", "--json")
    assert r.code == 0, r.err
    assert r.json()["auc"] > 0.9

    start, goal = "0.6,1.3,0.8", "3.4,1.35,0.8"
    r = run("plan", d / "room.hmap", "--start", start, "--goal", goal, "--radius", "0.2",
            "--seed", "2", "--png", tmp_path / "path.png", "-o",
            tmp_path / "path.csv", "--json", "-q")
    assert r.code == 0, r.err + r.out
    p = r.json()
    assert p["success"] and p["max_occupancy"] < 0.5
    path = np.loadtxt(tmp_path / "path.csv", delimiter=",", skiprows=1)
    assert path.shape[1] == 3
    # The ball's centre stays out of the box inflated by most of its radius.
    inside = np.all((path > np.array([1.5, 1.0, 0.0]) - 0.1) &
                    (path < np.array([2.5, 2.0, 1.6]) + 0.1), axis=1)
    assert not inside.any()
    assert (tmp_path / "path.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    r = run("compare", d / "room.hmap", "--start", start, "--goal", goal, "--radius", "0.2",
            "--planners", "sfgmp,rrtstar", "--reps", "1", "--budget", "0.3", "--out",
            tmp_path / "cmp", "--json", "-q")
    assert r.code == 0, r.err
    summary = r.json()["summary"]
    assert summary["sfgmp"]["success_rate"] == 1.0
    figures = json.loads((tmp_path / "cmp" / "figures.json").read_text())
    assert figures["slice_z"] == pytest.approx(0.8)
    assert len(figures["pairs"][0]["start"]) == 2  # projected onto the slice
    assert (tmp_path / "cmp" / "map.png").exists()


def test_export_refuses_2d_maps_and_unknown_formats(run, room3d, tmp_path):
    r = run("export", room3d / "room.hmap", "-o", tmp_path / "room.png")
    assert r.code == 1 and "room.png" in r.err
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 2, size=(500, 2))
    np.savetxt(tmp_path / "flat.csv", np.c_[x, x[:, 0] > 1], delimiter=",",
               header="x,y,label", comments="", fmt="%.4f")
    assert run("fit", tmp_path / "flat.csv", "-o", tmp_path / "flat.hmap", "-q").code == 0
    r = run("export", tmp_path / "flat.hmap", "-o", tmp_path / "flat.ot")
    assert r.code == 1 and "2D" in r.err
    assert not (tmp_path / "flat.ot").exists()
