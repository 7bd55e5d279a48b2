"""scripts/summarize.py: the main job's results/README.md from the files the pipeline wrote."""
import json
import subprocess
import sys

from conftest import ROOT

SCRIPT = ROOT / "scripts" / "summarize.py"


def summarize(results):
    proc = subprocess.run([sys.executable, str(SCRIPT), str(results)], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_every_section_with_its_table_and_figures(tmp_path):
    (tmp_path / "intel").mkdir()
    (tmp_path / "intel" / "convert.json").write_text(
        json.dumps({"n_scans": 910, "n_train": 100, "n_test": 10}))
    (tmp_path / "intel" / "fit.json").write_text(
        json.dumps({"features": "sparse", "n_features": 7, "train_seconds": 0.5}))
    (tmp_path / "intel" / "eval.json").write_text(
        json.dumps({"auc": 0.98123, "accuracy": 0.9, "nll": 0.2}))
    (tmp_path / "simulation").mkdir()
    (tmp_path / "simulation" / "simulation.md").write_text(
        "# Simulation study\n\n| run | success |\n|---|---|\n| SFGMP seed 0 | yes |\n")
    (tmp_path / "simulation" / "fig4b_convergence.png").write_bytes(b"\x89PNG")
    (tmp_path / "compare").mkdir()
    (tmp_path / "compare" / "table.md").write_text(
        "# sfgmp compare m.hmap\n\n| | SFGMP | RRT* |\n| --- | ---: | ---: |\n")
    (tmp_path / "compare" / "pair_00_convergence.png").write_bytes(b"\x89PNG")

    text = summarize(tmp_path)
    assert "| sparse | 7 | 0.50 | 0.9812 |" in text
    assert "## Simulation study (§IV-A)" in text
    assert "| SFGMP seed 0 | yes |" in text
    assert "![fig4b_convergence.png](simulation/fig4b_convergence.png)" in text
    assert "## SFGMP vs RRT* vs PRM* on Intel-Lab (Table I, Fig. 6)" in text
    assert "| | SFGMP | RRT* |" in text
    assert "![pair_00_convergence.png](compare/pair_00_convergence.png)" in text
    # Figures that were not written are not linked; the reports' own titles are dropped.
    assert "fig4a_sfgmp_paths.png" not in text
    assert "# Simulation study\n" not in text and "# sfgmp compare" not in text


def test_missing_parts_are_left_out(tmp_path):
    text = summarize(tmp_path)
    assert text.startswith("# sfgmp results")
    assert "##" not in text
