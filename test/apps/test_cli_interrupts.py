"""SIGINT / SIGTERM sent to a running `fit`, `convert` or `compare`: exit 130 / 143, every
existing output file left as it was (same bytes), and no temporary file left behind."""
import signal
import subprocess

import pytest

from test_cli_maps import carmen_room

EXPECTED = {signal.SIGINT: 130, signal.SIGTERM: 143}


def long_room_log(path, scans):
    """carmen_room() repeated: `scans` scans of the 6 m x 4 m room."""
    base = carmen_room(path.with_suffix(".base"), scans=60).read_text().splitlines()[1:]
    lines = [base[i % len(base)] for i in range(scans)]
    path.write_text("\n".join(lines) + "\n")
    return path


def default_signals():
    """In the child: SIGINT and SIGTERM at their default disposition. A test run started in the
    background (a non-interactive shell's `cmd &`, some CI runners) inherits SIGINT ignored, and
    sfgmp rightly stays immune to a signal its parent ignores (apps/main.cpp), so the test would
    wait for the whole command instead of interrupting it."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_DFL)


def interrupt(cli, args, sig, cwd, ready):
    """Starts `sfgmp ARGS`, waits for a stderr line containing `ready` (the work has begun),
    sends `sig` while it still runs, and returns (exit code, stderr)."""
    proc = subprocess.Popen([str(cli), *map(str, args)], cwd=cwd, stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=default_signals)
    seen = []
    for line in proc.stderr:
        seen.append(line)
        if ready in line:
            break
    assert proc.poll() is None, "the command ended before it could be interrupted: " + "".join(seen)
    proc.send_signal(sig)
    rest = proc.stderr.read()
    proc.wait(timeout=120)
    proc.stdout.close()
    proc.stderr.close()
    return proc.returncode, "".join(seen) + rest


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if ".tmp." in p.name)


@pytest.fixture(scope="module")
def room_data(tmp_path_factory, run):
    d = tmp_path_factory.mktemp("interrupt")
    log = carmen_room(d / "room.log", scans=60)
    r = run("convert", log, "-o", d / "train.hds", "-q")
    assert r.code == 0, r.err
    return d


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_fit_interrupted_leaves_the_old_map(cli, room_data, tmp_path, sig):
    out = tmp_path / "map.hmap"
    out.write_bytes(b"the previous map")
    code, err = interrupt(cli, ["fit", room_data / "train.hds", "-o", out, "--epochs", 100000],
                          sig, tmp_path, "fit:")
    assert code == EXPECTED[sig], err
    assert "interrupted" in err
    assert out.read_bytes() == b"the previous map"
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_convert_interrupted_writes_neither_output(cli, tmp_path, sig):
    log = long_room_log(tmp_path / "long.log", scans=1500)
    train, test = tmp_path / "train.hds", tmp_path / "test.hds"
    train.write_bytes(b"old train")
    code, err = interrupt(cli, ["convert", log, "-o", train, "--holdout-every", 4,
                                "--test-out", test, "--free-per-metre", 8], sig, tmp_path,
                          "convert:")
    assert code == EXPECTED[sig], err
    assert train.read_bytes() == b"old train"
    assert not test.exists()
    assert leftovers(tmp_path) == []


def test_compare_interrupted_leaves_no_results(cli, room_data, tmp_path):
    r = subprocess.run([str(cli), "fit", room_data / "train.hds", "-o", tmp_path / "room.hmap",
                        "-q"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    pairs = tmp_path / "pairs.csv"
    pairs.write_text("start_x,start_y,goal_x,goal_y\n" +
                     "".join(f"0.8,{0.8 + 0.1 * k},5.2,{3.2 - 0.1 * k}\n" for k in range(6)))
    out = tmp_path / "cmp"
    code, err = interrupt(cli, ["compare", tmp_path / "room.hmap", "--pairs", pairs,
                                "--planners", "sfgmp,rrtstar", "--reps", 20, "--budget", 0.5,
                                "--out", out], signal.SIGINT, tmp_path, "compare")
    assert code == 130, err
    files = [p for p in out.rglob("*") if p.is_file()] if out.exists() else []
    assert files == []
    assert leftovers(tmp_path) == [] and (not out.exists() or leftovers(out) == [])
