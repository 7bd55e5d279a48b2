"""The documentation is executed: every shell command and Python snippet of README.md,
python/README.md and datasets/README.md is run, shortened where a flag allows (fewer seeds,
repetitions, a shorter time budget; a benchmark's --help), in a fresh working folder outside the
checkout, so that a stale example fails CI. A command the table below does not know fails the
test too: a new example must say how it is run."""
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ["README.md", "python/README.md", "datasets/README.md"]

# How each documented shell command runs: (pattern, how). `how` is "run", a list of
# (flag text, shortened text) substitutions, "help" (the program's --help: a benchmark or the
# paper's reproduction runs for minutes to hours; their own tests run them), or ("skip", why).
SHELL = [
    (r"^bash scripts/reproduce\.sh", "help"),
    (r"^bash scripts/test\.sh", ("skip", "this test runs inside scripts/test.sh")),
    (r"^pip install \.$", ("skip", "installs into the environment; CI builds the same module")),
    (r"^cmake ", ("skip", "the build itself, done before any test runs")),
    (r"^PYTHONPATH=build/python python3 -m pytest", ("skip", "scripts/test.sh runs this suite")),
    (r"^python3 -c ", "run"),
    (r"observations2map map\.ini|out_sfgmp__mrpt__CHilbertMap_00\.hmap",
     ("skip", "needs the .ini of test/mrpt/observations2map_path.sh, which ctest runs: exactly "
              "this path")),
    (r"^(sfgmp|python3 -m sfgmp\.plot) .*(geb079|cmp3d/)",
     ("skip", "the 3D example (minutes on a full OctoMap): test/apps/test_cli_3d.py runs the same "
              "convert / fit / export / plan / compare flow on a cut OctoMap")),
    (r"^python3 bench/", "help"),
    (r"^build/bench/", "help"),
    (r"^sfgmp simulate ", [("--seeds 10", "--seeds 1")]),
    (r"^sfgmp compare ", [("--reps 10", "--reps 1"), ("--budget 1.0", "--budget 0.2")]),
    (r"^sfgmp ", "run"),
    (r"^sha256sum -c ", "run"),
]


def fenced_blocks(path):
    """(language, text, first line number) of every fenced block of a markdown file."""
    out, lang, start, body = [], None, 0, []
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if line.startswith("```"):
            if lang is None:
                lang, start, body = line[3:].strip(), number + 1, []
            else:
                out.append((lang, "\n".join(body), start))
                lang = None
        elif lang is not None:
            body.append(line)
    return out


def shell_commands(doc):
    """(line number, command) of every shell command of `doc`: lines of sh blocks and of
    unlabelled blocks that start with a command (a here-document stays with its command)."""
    commands = []
    for lang, text, start in fenced_blocks(ROOT / doc):
        if lang not in ("sh", "bash", ""):
            continue
        lines = text.splitlines()
        i = 0
        while i < len(lines):
            line = re.sub(r"\s+#.*$", "", lines[i]).strip()
            if "<<'EOF'" in line:  # a here-document: the command with its body
                end = lines.index("EOF", i)
                commands.append((start + i, "\n".join(lines[i:end + 1])))
                i = end + 1
                continue
            if line and not line.startswith("#") and (lang or re.match(r"^[a-z0-9_]+ ", line)):
                commands.append((start + i, line))
            i += 1
    return commands


def how(command):
    for pattern, action in SHELL:
        if re.search(pattern, command):
            return action
    return None


def environment():
    env = dict(os.environ)
    build = ROOT / os.environ.get("BUILD_DIR", "build")
    env["PATH"] = f"{build / 'apps'}{os.pathsep}{env['PATH']}"
    env["PYTHONPATH"] = f"{build / 'python'}{os.pathsep}{env.get('PYTHONPATH', '')}"
    return env


def run_shell(command, cwd, timeout=1200):
    return subprocess.run(["bash", "-c", command], cwd=cwd, env=environment(), text=True,
                          capture_output=True, timeout=timeout, stdin=subprocess.DEVNULL)


def has_benchmarks(build):
    """Whether the build holds the benchmark programs: the sanitizer builds leave them out (the
    unit stage runs their documented commands)."""
    cache = ROOT / build / "CMakeCache.txt"
    return not cache.exists() or "SFGMP_BUILD_BENCH:BOOL=OFF" not in cache.read_text()


def data_dir():
    return Path(os.environ.get("SFGMP_DATA", ROOT.parent / "shared" / "datasets"))


def test_every_documented_command_is_known():
    unknown = [f"{doc}:{line}: {cmd}" for doc in DOCS for line, cmd in shell_commands(doc)
               if how(cmd) is None]
    assert not unknown, "commands the doc test does not know how to run: " + "; ".join(unknown)
    assert any(cmd.startswith("sfgmp compare") for _, cmd in shell_commands("README.md"))


@pytest.mark.parametrize("doc", DOCS)
def test_shell_commands_run(doc, tmp_path):
    if not (data_dir() / "intel" / "intel.gfs.log").exists():
        pytest.skip(f"the datasets are not in {data_dir()}")
    ran = 0
    for line, command in shell_commands(doc):
        action = how(command)
        if isinstance(action, tuple):
            continue  # ("skip", why)
        cwd = tmp_path
        if command.startswith("sha256sum"):
            cwd = data_dir()  # "run inside the dataset folder"
        elif command.startswith(("bash scripts/", "python3 bench/", "build/")):
            cwd = ROOT
        build = os.environ.get("BUILD_DIR", "build")
        if command.startswith("build/bench/") and not has_benchmarks(build):
            continue
        if command.startswith("build/") and build != "build":
            command = build + command[len("build"):]
        if action == "help":
            command = command.split()[0:2] if command.startswith(("bash", "python3")) else \
                command.split()[0:1]
            command = shlex.join(command + ["--help"])
        elif isinstance(action, list):
            for flag, shorter in action:
                assert flag in command, f"{doc}:{line}: '{flag}' is no longer in {command!r}"
                command = command.replace(flag, shorter)
        r = run_shell(command, cwd)
        assert r.returncode == 0, (f"{doc}:{line}: `{command}` exited {r.returncode}\n"
                                   f"stdout: {r.stdout[-2000:]}\nstderr: {r.stderr[-2000:]}")
        if "--json" in command:
            lines = [x for x in r.stdout.splitlines() if x.strip()]
            assert len(lines) == 1 and '"success":true' in lines[0], (doc, line, r.stdout)
        if command.startswith("sfgmp compare"):
            # A long command says how long it will take.
            assert re.search(r"about \d+ (s|min)", r.stderr), r.stderr[-2000:]
        ran += 1
    assert ran > 0 or doc == "python/README.md"


@pytest.mark.parametrize("doc", DOCS)
def test_python_snippets_run(doc, tmp_path):
    """The Python blocks of one document run in order in one interpreter (later blocks use
    the names earlier ones define), from a working folder outside the checkout."""
    code = "\n\n".join(text for lang, text, _ in fenced_blocks(ROOT / doc) if lang == "python")
    if not code:
        pytest.skip(f"{doc} has no Python snippet")
    if not (data_dir() / "intel" / "intel.gfs.log").exists():
        pytest.skip(f"the datasets are not in {data_dir()}")
    r = subprocess.run([sys.executable, "-W", "error", "-c", code], cwd=tmp_path,
                       env=environment(), text=True, capture_output=True, timeout=1200,
                       stdin=subprocess.DEVNULL)
    assert r.returncode == 0, f"{doc}: the Python snippets failed\n{r.stderr[-3000:]}"
    assert r.stdout.strip(), f"{doc}: the snippets printed nothing"
