"""`sfgmp convert / fit / eval / render`: outputs, JSON keys, exit codes and error messages."""
import math
import struct

import pytest


def carmen_room(path, scans=60, corrupt_line=None):
    """A synthetic CARMEN log: the robot in a 6 m x 4 m room, 180-beam FLASER scans."""
    import math
    lines = ["# synthetic room"]
    for s in range(scans):
        x, y, th = 1.0 + 4.0 * s / scans, 2.0, 0.3 * s
        ranges = []
        for i in range(180):
            a = th + math.radians(i - 90)
            c, d = math.cos(a), math.sin(a)
            t = min([v for v in ((6 - x) / c if c > 1e-9 else math.inf, -x / c if c < -1e-9 else math.inf,
                                 (4 - y) / d if d > 1e-9 else math.inf, -y / d if d < -1e-9 else math.inf)])
            ranges.append(f"{t:.3f}")
        lines.append(f"FLASER 180 {' '.join(ranges)} {x} {y} {th} {x} {y} {th} {s * 0.1:.2f} host {s * 0.1:.2f}")
    if corrupt_line is not None:
        lines[corrupt_line] = lines[corrupt_line].replace("FLASER 180 ", "FLASER 180 abc ", 1)
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def room(tmp_path_factory):
    d = tmp_path_factory.mktemp("room")
    return carmen_room(d / "room.log"), d


def test_help_and_version(run):
    r = run("--help")
    assert r.code == 0 and "convert" in r.out and "Exit codes" in r.out
    for cmd in ("convert", "fit", "eval", "render"):
        r = run(cmd, "--help")
        assert r.code == 0 and "--json" in r.out, cmd
    assert run("--version").code == 0


@pytest.mark.parametrize("args", [["bogus"], ["bogus", "--help"], ["-q", "bogus", "x.hmap"]])
def test_an_unknown_command_is_named_and_is_a_usage_error(run, args):
    r = run(*args)
    assert r.code == 2, (r.out, r.err)
    assert "unknown command 'bogus'" in r.err
    assert "plan" in r.err and "convert" in r.err  # the commands there are
    assert r.out == ""  # no help text when the command line is wrong


def test_convert_fit_eval_render_end_to_end(run, room):
    log, d = room
    r = run("convert", log, "-o", d / "train.hds", "--holdout-every", 4, "--block-size", 5,
            "--test-out", d / "test.csv", "--json", "-q")
    assert r.code == 0, r.err
    j = r.json()
    assert j["n_scans"] == 60 and j["n_train"] > 0 and j["n_test"] > 0
    assert (d / "test.csv").read_text().startswith("x,y,label")
    r = run("fit", d / "train.hds", "-o", d / "room.hmap", "--json", "-q")
    assert r.code == 0, r.err
    j = r.json()
    assert set(j) >= {"train_seconds", "n_points", "n_features"} and j["n_points"] > 0
    r = run("eval", d / "room.hmap", d / "test.csv", "--json")
    assert r.code == 0, r.err
    j = r.json()
    assert set(j) >= {"auc", "accuracy", "nll", "n_points"}
    assert j["auc"] > 0.9
    r = run("render", d / "room.hmap", "-o", d / "room.png", "--points", d / "test.csv", "-q",
            "--pixel-size", "0.1", "--json")
    assert r.code == 0, r.err
    j = r.json()
    xmin, ymin, xmax, ymax = j["window"]
    # The raster is the window, one pixel per 0.1 m cell (rounded up), and nothing else.
    assert j["width"] == math.ceil((xmax - xmin) / 0.1 - 1e-9)
    assert j["height"] == math.ceil((ymax - ymin) / 0.1 - 1e-9)
    import matplotlib.image
    assert matplotlib.image.imread(d / "room.png").shape[:2] == (j["height"], j["width"])


def test_fit_reads_csv_with_minus_one_labels_and_extra_columns(run, tmp_path):
    rows = ["id,label,y,x"]
    for i in range(400):
        x, y = (i % 20) * 0.1, (i // 20) * 0.1
        rows.append(f"{i},{1 if x > 1.0 else -1},{y},{x}")
    (tmp_path / "d.csv").write_text("\n".join(rows) + "\n")
    r = run("fit", tmp_path / "d.csv", "-o", tmp_path / "d.hmap", "--json", "-q")
    assert r.code == 0, r.err
    assert r.json()["n_points"] == 400
    assert run("eval", tmp_path / "d.hmap", tmp_path / "d.csv", "--json").json()["auc"] > 0.95


def test_malformed_log_names_file_and_line_and_lenient_skips(run, tmp_path):
    log = carmen_room(tmp_path / "bad.log", scans=10, corrupt_line=4)
    r = run("convert", log, "-o", tmp_path / "out.hds", "-q")
    assert r.code == 1
    assert "bad.log:5" in r.err and r.err.count("\n") == 1
    assert not (tmp_path / "out.hds").exists()
    r = run("convert", log, "-o", tmp_path / "out.hds", "--lenient", "--json", "-q")
    assert r.code == 0 and r.json()["malformed_lines"] == 1 and r.json()["n_scans"] == 9


def test_bad_arguments_are_usage_errors(run, room):
    log, d = room
    assert run("fit", d / "train.hds", "-o", d / "x.hmap", "--gamma", "-1").code == 2
    assert run("fit", d / "train.hds", "-o", d / "x.hmap", "--features", "wavelet").code == 2
    assert run("convert").code == 2
    r = run("fit", d / "missing.hds", "-o", d / "x.hmap")
    assert r.code == 1 and "missing.hds" in r.err


def test_every_beam_sampling_field_is_an_option_of_convert(run, room, tmp_path):
    """convert's beam options are ScanSamplingOptions' fields: each is in --help, a bad value
    names its flag (exit 2), and --free-margin (keep free points this far before the return)
    moves the free points back from the walls."""
    log, _ = room
    r = run("convert", "--help")
    for flag in ("--range-limit", "--free-per-metre", "--no-return-cutoff", "--free-margin",
                 "--surface-free-depth", "--surface-free-spacing", "--surface-free-incidence"):
        assert flag in r.out, flag
    r = run("convert", log, "-o", tmp_path / "x.hds", "--free-margin", "-0.1")
    assert r.code == 2 and "--free-margin" in r.err, r.err
    r = run("convert", log, "-o", tmp_path / "x.hds", "--surface-free-spacing", "0")
    assert r.code == 2 and "--surface-free-spacing" in r.err, r.err

    import numpy as np
    sfgmp = pytest.importorskip("sfgmp")

    def free_gap(*extra):
        """The smallest distance from a free point to the room's walls (6 m x 4 m)."""
        out = tmp_path / f"margin{len(extra)}.hds"
        assert run("convert", log, "-o", out, "-q", *extra).code == 0
        data = sfgmp.load_dataset(str(out))
        free = data.points[data.labels == 0]
        return min(free[:, 0].min(), 6 - free[:, 0].max(), free[:, 1].min(), 4 - free[:, 1].max())

    # The margin is along the beam: from a wall hit at incidence a, margin * sin(a) across it
    # (at least 0.118 m here, where the room's beams hit its walls no flatter than 23 degrees).
    assert free_gap() < 0.05
    assert free_gap("--free-margin", "0.3") > 0.1


def test_truncated_map_is_rejected_and_existing_output_survives(run, room):
    log, d = room
    run("convert", log, "-o", d / "all.hds", "-q")
    assert run("fit", d / "all.hds", "-o", d / "good.hmap", "-q").code == 0
    data = (d / "good.hmap").read_bytes()
    (d / "cut.hmap").write_bytes(data[: len(data) // 2])
    r = run("eval", d / "cut.hmap", d / "all.hds")
    assert r.code == 1 and "cut.hmap" in r.err
    # A failing fit leaves an existing map untouched (atomic writes).
    (d / "bad.csv").write_text("x,y,label\n0,0,1\n1,nan,0\n")
    before = (d / "good.hmap").read_bytes()
    r = run("fit", d / "bad.csv", "-o", d / "good.hmap")
    assert r.code == 1 and "bad.csv:3" in r.err
    assert (d / "good.hmap").read_bytes() == before


def test_intel_log_converts_to_the_documented_split(run, data_dir, tmp_path):
    log = data_dir / "intel" / "intel.gfs.log"
    if not log.exists():
        pytest.skip("Intel-Lab log not available")
    # The default, the reference sampling (no surface band), samples every scan alike.
    r = run("convert", log, "-o", tmp_path / "r.hds", "--holdout-every", 10,
            "--test-out", tmp_path / "rh.hds", "--json", "-q")
    assert r.code == 0, r.err
    j = r.json()
    assert j["n_scans"] == 910
    # 910 scans in blocks of 10: blocks 9, 19, ..., 89 are held out -> 9 blocks of 10 scans.
    assert 0.08 < j["n_test"] / j["n_points"] < 0.12
    assert j["n_points"] == j["n_train"] + j["n_test"]
    # The surface band goes into the training points only: the held-out file is the reference
    # sampling's, byte for byte.
    r = run("convert", log, "-o", tmp_path / "t.hds", "--holdout-every", 10,
            "--test-out", tmp_path / "h.hds", "--surface-free-depth", 0.3393, "--json", "-q")
    assert r.code == 0, r.err
    d = r.json()
    assert d["n_test"] == j["n_test"] and d["n_train"] > 1.5 * j["n_train"]
    assert d["n_points"] == d["n_train"] + d["n_test"]
    assert (tmp_path / "h.hds").read_bytes() == (tmp_path / "rh.hds").read_bytes()
    raw = (tmp_path / "t.hds").read_bytes()
    assert raw[:8] == b"SFGMPHDS" and struct.unpack("<I", raw[12:16])[0] == 2


def test_carmen_to_rawlog_and_back_gives_the_same_dataset(run, room, tmp_path):
    log, _ = room
    r = run("convert", log, "-o", tmp_path / "room.rawlog", "-q")
    if r.code != 0 and "no MRPT support" in r.err:
        pytest.skip("built without MRPT")
    assert r.code == 0, r.err
    direct = run("convert", log, "-o", tmp_path / "a.csv", "--json", "-q").json()
    via = run("convert", tmp_path / "room.rawlog", "-o", tmp_path / "b.csv", "--json", "-q").json()
    assert via["n_scans"] == direct["n_scans"] == 60
    assert via["n_points"] == direct["n_points"] and via["n_occupied"] == direct["n_occupied"]


@pytest.mark.parametrize("output,fmt", [("room.simplemap", None), ("room.rawlog", "actions"),
                                        ("room.rawlog", "observations")])
def test_carmen_to_mrpt_files_with_holdout_gives_the_same_split(run, room, tmp_path, output, fmt):
    """Scans written for MRPT (either rawlog layout, or a simple map) and read back sample to the
    same training points as the log itself; the held-out points are those of a dataset output."""
    log, _ = room
    extra = ["--rawlog-format", fmt] if fmt else []
    r = run("convert", log, "-o", tmp_path / output, "--holdout-every", 3, "--block-size", 5,
            "--test-out", tmp_path / "test.csv", *extra, "--json", "-q")
    if r.code != 0 and "no MRPT support" in r.err:
        pytest.skip("built without MRPT")
    assert r.code == 0, r.err
    j = r.json()
    assert j["n_scans"] == 60 and j["n_train_scans"] == 40 and j["n_test_scans"] == 20
    if fmt:
        assert j["rawlog_format"] == fmt
    direct = run("convert", log, "-o", tmp_path / "train.csv", "--holdout-every", 3,
                 "--block-size", 5, "--test-out", tmp_path / "direct_test.csv", "--json", "-q").json()
    assert j["n_test"] == direct["n_test"]
    assert (tmp_path / "test.csv").read_bytes() == (tmp_path / "direct_test.csv").read_bytes()
    back = run("convert", tmp_path / output, "-o", tmp_path / "back.csv", "--json", "-q").json()
    assert back["n_scans"] == 40


def test_rawlog_format_is_checked(run, room, tmp_path):
    log, _ = room
    r = run("convert", log, "-o", tmp_path / "x.rawlog", "--rawlog-format", "frames")
    assert r.code == 2 and "frames" in r.err
    r = run("convert", log, "-o", tmp_path / "x.hds", "--rawlog-format", "actions")
    assert r.code == 2 and "--rawlog-format" in r.err
    r = run("convert", log, "-o", tmp_path / "x.hds", "--holdout-every", 2,
            "--test-out", tmp_path / "t.simplemap")
    assert r.code == 2 and "t.simplemap" in r.err
