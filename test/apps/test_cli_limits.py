"""The memory budget on the command line: `--max-memory SIZE` (before or after the subcommand)
and SFGMP_MAX_MEMORY; sizes from files and options that would not fit end in a message naming the
input, the memory it would need and the budget (exit 1), never in std::bad_alloc."""
import os
import subprocess

import pytest

from test_cli_maps import carmen_room


@pytest.fixture(scope="module")
def dataset(tmp_path_factory, run):
    d = tmp_path_factory.mktemp("limits")
    log = carmen_room(d / "room.log", scans=30)
    r = run("convert", log, "-o", d / "train.hds", "-q")
    assert r.code == 0, r.err
    return d / "train.hds"


def run_env(cli, *args, env=None):
    full = dict(os.environ)
    full.pop("SFGMP_MAX_MEMORY", None)
    full.update(env or {})
    return subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True,
                          timeout=300, stdin=subprocess.DEVNULL, env=full)


def test_fourier_components_name_the_option_and_the_memory(run, dataset, tmp_path):
    r = run("fit", dataset, "-o", tmp_path / "f.hmap", "--features", "fourier",
            "--components", 200000000, "-q")
    assert r.code == 1, r.err
    assert "option components = 200000000" in r.err and "would exceed the memory budget" in r.err
    assert "TiB" in r.err and "bad_alloc" not in r.err
    assert not (tmp_path / "f.hmap").exists()


def test_sparse_spacing_names_the_option(run, dataset, tmp_path):
    r = run("fit", dataset, "-o", tmp_path / "s.hmap", "--spacing", 1e-5, "-q")
    assert r.code == 1, r.err
    assert "option spacing = 1e-05 m" in r.err and "would exceed the memory budget" in r.err


@pytest.mark.parametrize("where", ["before", "after"])
def test_max_memory_flag_bounds_every_reader(cli, dataset, tmp_path, where):
    size = dataset.stat().st_size
    args = ["fit", dataset, "-o", tmp_path / "m.hmap", "-q"]
    flag = ["--max-memory", f"{size // 2}"]
    r = run_env(cli, *(flag + args if where == "before" else args + flag))
    assert r.returncode == 1, r.stderr
    assert str(dataset) in r.stderr and "would exceed the memory budget" in r.stderr
    assert not (tmp_path / "m.hmap").exists()
    # With room for it, the same command works.
    r = run_env(cli, "--max-memory", "1G", *args)
    assert r.returncode == 0, r.stderr


def test_environment_variable_is_the_default_budget(cli, dataset, tmp_path):
    size = dataset.stat().st_size
    args = ["fit", dataset, "-o", tmp_path / "e.hmap", "-q"]
    r = run_env(cli, *args, env={"SFGMP_MAX_MEMORY": str(size // 2)})
    assert r.returncode == 1 and "would exceed the memory budget" in r.stderr, r.stderr
    # The flag overrides the variable.
    r = run_env(cli, "--max-memory", "1G", *args, env={"SFGMP_MAX_MEMORY": str(size // 2)})
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("env,flag", [({"SFGMP_MAX_MEMORY": "lots"}, []),
                                      ({}, ["--max-memory", "lots"]),
                                      ({}, ["--max-memory", "-1G"])])
def test_malformed_budget_is_a_usage_error(cli, dataset, tmp_path, env, flag):
    r = run_env(cli, *flag, "fit", dataset, "-o", tmp_path / "x.hmap", "-q", env=env)
    assert r.returncode == 2, r.stderr
    name = "SFGMP_MAX_MEMORY" if env else "--max-memory"
    assert name in r.stderr and "is not a byte size" in r.stderr


def test_help_documents_the_flag(run):
    r = run("--help")
    assert r.code == 0 and "--max-memory" in r.out
