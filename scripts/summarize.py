#!/usr/bin/env python3
"""Writes the results summary (markdown) of scripts/reproduce.sh from the JSON it produced."""
import json
import os
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None


def main(results):
    out = ["# sfgmp results", ""]
    conv = load(os.path.join(results, "intel", "convert.json"))
    fit = load(os.path.join(results, "intel", "fit.json"))
    ev = load(os.path.join(results, "intel", "eval.json"))
    if fit and ev:
        out += [
            "## Intel-Lab Hilbert map (held-out scan blocks)",
            "",
            f"{conv['n_scans']} scans; {conv['n_train']} training points, "
            f"{conv['n_test']} held-out points (every 10th block of 10 scans).",
            "",
            "| features | n_features | fit (s) | AUC | accuracy | NLL |",
            "|---|---:|---:|---:|---:|---:|",
            f"| {fit['features']} | {fit['n_features']} | {fit['train_seconds']:.2f} | "
            f"{ev['auc']:.4f} | {ev['accuracy']:.4f} | {ev['nll']:.4f} |",
            "",
            "![Intel-Lab map](intel/map_figure.png)",
            "",
        ]
    sections = (
        ("simulation", "simulation.md", "Simulation study (§IV-A)",
         ["fig3_rkhs_hilbert_map.png", "fig4a_sfgmp_paths.png", "fig4b_convergence.png"]),
        ("compare", "table.md", "SFGMP vs RRT* vs PRM* on Intel-Lab (Table I, Fig. 6)",
         ["pair_00_sfgmp.png", "pair_00_rrtstar.png", "pair_00_prmstar.png",
          "pair_00_convergence.png"]),
    )
    for name, table_file, title, figures in sections:
        table = os.path.join(results, name, table_file)
        if not os.path.exists(table):
            continue
        text = open(table).read().strip()
        if text.startswith("# "):  # the report's own title: this section's heading replaces it
            text = text.split("\n", 1)[1].strip() if "\n" in text else ""
        out += [f"## {title}", "", text, ""]
        for fig in figures:
            if os.path.exists(os.path.join(results, name, fig)):
                out += [f"![{fig}]({name}/{fig})", ""]
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results")
