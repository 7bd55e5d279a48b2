"""scripts/fetch_data.sh, offline: a folder that already holds the files, downloads served from a
local folder (file://), checksum failures (present and downloaded), no network (a refused
loopback port), and the real datasets/README.md's table read into the right origins."""
import hashlib
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "fetch_data.sh"
NO_NETWORK = "http://127.0.0.1:9"  # the discard port: refused at once, nothing leaves the host

FILES = {"intel/a.log": b"FLASER 1 2 3\n", "octomap/b.bt": b"# Octomap OcTree binary file\n"}


def readme(tmp_path, files=FILES, sha=None):
    """A datasets README whose table names `files` (first row with its own origin, the second
    'same repository and commit')."""
    rows = []
    for k, (name, content) in enumerate(files.items()):
        digest = (sha or {}).get(name, hashlib.sha256(content).hexdigest())
        origin = ("`owner/repo` : `data/a.log` @ `abc123`" if k == 0
                  else "same repository and commit : `" + Path(name).name + "`")
        rows.append(f"| `{name}` | {len(content)} | `{digest}` | {origin} | none |")
    text = "# Datasets\n\n## Files, sizes and checksums\n\n| file | bytes | sha256 | origin | " \
           "licence |\n| --- | --- | --- | --- | --- |\n" + "\n".join(rows) + "\n\n## Next\n"
    path = tmp_path / "README.md"
    path.write_text(text)
    return path


def origin(tmp_path, files=FILES):
    """A local copy of the origin, laid out as raw.githubusercontent.com: owner/repo/ref/path."""
    base = tmp_path / "origin"
    for k, (name, content) in enumerate(files.items()):
        path = base / "owner" / "repo" / "abc123" / ("data/a.log" if k == 0 else Path(name).name)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(content)
    return "file://" + str(base)


def fetch(*args, readme_path, base=NO_NETWORK, env=None):
    # The script runs no sfgmp code: a sanitizer runtime preloaded for the Python suite (the asan
    # stage of scripts/test.sh) stays out of the tools it runs (one aborted under it).
    e = {k: v for k, v in os.environ.items() if k not in ("SFGMP_DATA", "LD_PRELOAD")}
    e.update({"SFGMP_DATASETS_README": str(readme_path), "SFGMP_FETCH_URL_BASE": base})
    e.update(env or {})
    return subprocess.run(["bash", str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          env=e, timeout=60)


def test_a_folder_that_holds_the_files_is_checked_and_nothing_is_downloaded(tmp_path):
    data = tmp_path / "data"
    for name, content in FILES.items():
        (data / name).parent.mkdir(parents=True, exist_ok=True)
        (data / name).write_bytes(content)
    r = fetch("--data-dir", data, readme_path=readme(tmp_path))  # no network: must not need it
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("present, sha256 ok") == 2
    assert "downloading" not in r.stdout


def test_missing_files_are_downloaded_checked_and_moved_into_place(tmp_path):
    data = tmp_path / "data"
    r = fetch("--data-dir", data, readme_path=readme(tmp_path), base=origin(tmp_path))
    assert r.returncode == 0, r.stderr
    for name, content in FILES.items():
        assert (data / name).read_bytes() == content
    assert not list(data.rglob(".*.part.*"))  # no temporary file left behind
    # Run again: everything is present now.
    again = fetch("--data-dir", data, readme_path=readme(tmp_path))
    assert again.returncode == 0 and "downloading" not in again.stdout


def test_the_folder_is_found_as_every_tool_finds_it(tmp_path):
    data = tmp_path / "from_env"
    r = fetch(readme_path=readme(tmp_path), base=origin(tmp_path), env={"SFGMP_DATA": str(data)})
    assert r.returncode == 0, r.stderr
    assert (data / "intel" / "a.log").exists()


def test_checksum_failures_name_the_file_and_keep_nothing_wrong(tmp_path):
    # A present file that is not the published one: reported, left alone, exit 1.
    data = tmp_path / "data"
    (data / "intel").mkdir(parents=True)
    (data / "intel" / "a.log").write_bytes(b"something else\n")
    r = fetch("--data-dir", data, "intel/a.log", readme_path=readme(tmp_path))
    assert r.returncode == 1
    assert str(data / "intel" / "a.log") in r.stderr
    assert hashlib.sha256(FILES["intel/a.log"]).hexdigest() in r.stderr
    assert (data / "intel" / "a.log").read_bytes() == b"something else\n"
    # A download whose bytes do not match the table: not kept.
    wrong = {"octomap/b.bt": "0" * 64}
    r = fetch("--data-dir", data, "octomap/b.bt", readme_path=readme(tmp_path, sha=wrong),
              base=origin(tmp_path))
    assert r.returncode == 1
    assert "was not kept" in r.stderr
    assert not (data / "octomap" / "b.bt").exists()
    assert not list(data.rglob(".*.part.*"))


def test_without_a_network_it_says_what_to_do(tmp_path):
    data = tmp_path / "data"
    r = fetch("--data-dir", data, readme_path=readme(tmp_path))
    assert r.returncode == 3
    assert "no network" in r.stderr
    assert "copy the files" in r.stderr and str(data) in r.stderr and "SFGMP_DATA" in r.stderr
    assert not any(p.is_file() for p in data.rglob("*"))
    # --check downloads nothing and names each missing file's origin.
    r = fetch("--data-dir", data, "--check", readme_path=readme(tmp_path))
    assert r.returncode == 3
    assert f"{NO_NETWORK}/owner/repo/abc123/data/a.log" in r.stderr


def test_bad_arguments(tmp_path):
    assert fetch("--bogus", readme_path=readme(tmp_path)).returncode == 2
    r = fetch("--data-dir", tmp_path, "intel/nope.log", readme_path=readme(tmp_path))
    assert r.returncode == 2 and "intel/nope.log" in r.stderr
    assert fetch("--help", readme_path=readme(tmp_path)).returncode == 0


def test_the_projects_table_gives_every_dataset_its_raw_github_origin(tmp_path):
    r = fetch("--data-dir", tmp_path / "empty", "--check",
              readme_path=ROOT / "datasets" / "README.md")
    assert r.returncode == 3
    expected = [
        "LionelOtt/hilbert_maps_rss2015/2e04b354945e5a2cd04348b3f36285b1ddb51212/datasets/"
        "intel.gfs.log",
        "OctoMap/octomap/v1.10.0/octomap/share/data/geb079.bt",
        "OctoMap/octomap/v1.10.0/octomap/share/data/spherical_scan.graph",
        "Yonder-Dynamics/vfh3d/3256de1b55594092b859bb65691cafb88890cb69/fr_079.bt",
        "Yonder-Dynamics/vfh3d/3256de1b55594092b859bb65691cafb88890cb69/fr_078_tidyup.bt",
        "Yonder-Dynamics/vfh3d/3256de1b55594092b859bb65691cafb88890cb69/fr_campus.bt",
    ]
    for url in expected:
        assert f"{NO_NETWORK}/{url}" in r.stderr, url
    shared = ROOT.parent / "shared" / "datasets"
    if not (shared / "octomap" / "fr_campus.bt").exists():
        pytest.skip("the shared dataset folder is not here")
    # The shared copies are the published files.
    r = fetch("--data-dir", shared, "--check", readme_path=ROOT / "datasets" / "README.md")
    assert r.returncode == 0, r.stderr
