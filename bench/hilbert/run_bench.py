#!/usr/bin/env python3
"""Issue 2's map benchmark, in one run on one Intel-Lab split.

Runs ``bench_hilbert`` (sfgmp's three feature types, MRPT's occupancy grid at 5 and 10 cm, query
throughput), then builds the same model the way a Python user would -- scikit-learn's
``RBFSampler`` / ``Nystroem`` + ``SGDClassifier(loss="log_loss", penalty="elasticnet")`` -- on the
very same train/test points, and prints one table with every figure beside its baseline.

The dense feature maps (Fourier, Nystrom) are printed beside their scikit-learn counterparts at
the same kernel and feature count, with the time and AUC ratios from this run. Both draw their
features at random, and one draw's AUC moves by about 0.01-0.02 with the seed, so the AUC is
compared as the mean over seeds 0 .. N-1 on each side (`--seeds`, random_state for scikit-learn);
the fits are timed at seed 0.

Usage: run_bench.py [--build build] [--data-dir DIR] [--out DIR] [--reps 3] [--seeds 3]
                    [--features sparse,fourier,nystrom]
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def load_csv(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, :2], data[:, 2].astype(int)


SKLEARN_NAMES = {"fourier": "RBFSampler(1000) + SGDClassifier",
                 "nystrom": "Nystroem(300) + SGDClassifier"}


def sklearn_rows(train_csv, test_csv, kinds, seeds=1):
    from sklearn.kernel_approximation import Nystroem, RBFSampler
    from sklearn.linear_model import SGDClassifier
    from sklearn.metrics import roc_auc_score

    xtr, ytr = load_csv(train_csv)
    xte, yte = load_csv(test_csv)
    rows = {}
    # Same kernels and sizes as sfgmp's defaults for the global approximations (gamma 2 / m^2).
    makers = {
        "fourier": lambda seed: RBFSampler(gamma=2.0, n_components=1000, random_state=seed),
        "nystrom": lambda seed: Nystroem(gamma=2.0, n_components=300, random_state=seed),
    }
    for kind in kinds:
        name = SKLEARN_NAMES[kind]
        for seed in range(seeds):  # seed 0 is the timed fit; the others give the AUC's spread
            t0, c0 = time.perf_counter(), time.process_time()
            features = makers[kind](seed).fit(xtr)
            ftr = features.transform(xtr)
            clf = SGDClassifier(loss="log_loss", penalty="elasticnet", alpha=1e-6, l1_ratio=0.15,
                                max_iter=5, tol=None, random_state=seed)
            clf.fit(ftr, ytr)
            fit_seconds = time.perf_counter() - t0
            fit_cpu_seconds = time.process_time() - c0  # all threads (BLAS included)
            p = clf.predict_proba(features.transform(xte))[:, 1]
            auc = float(roc_auc_score(yte, p))
            if seed == 0:
                rows[name] = {
                    "kind": kind,
                    "fit_seconds": fit_seconds,
                    "fit_cpu_seconds": fit_cpu_seconds,
                    "auc": auc,
                    "accuracy": float(np.mean((p > 0.5) == (yte == 1))),
                    "auc_by_seed": [],
                }
            rows[name]["auc_by_seed"].append(auc)
            print(f"sklearn {name} seed {seed}: fit {fit_seconds:.2f} s AUC {auc:.4f}",
                  file=sys.stderr)
    return rows


def report(lines, checks, out, results):
    """Prints the table with the checks, writes table.md and results.json; 0 when all pass."""
    for name, ok, value in checks:
        lines.append(f"- {name}: {value} — {'PASS' if ok else 'FAIL'}")
    table = "\n".join(lines)
    print(table)
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(table + "\n")
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    return 0 if all(ok for _, ok, _ in checks) else 1


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--data-dir", default=os.environ.get("SFGMP_DATA",
                                                         os.path.join(root, "..", "shared",
                                                                      "datasets")))
    ap.add_argument("--out", default=os.path.join(root, "results", "bench_hilbert"))
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=3,
                    help="Fourier / Nystrom: AUC over seeds (random_state) 0 .. N-1 on both sides; "
                         "the fits are timed at seed 0")
    ap.add_argument("--features", default="sparse,fourier,nystrom",
                    help="feature kinds to fit (comma-separated); queries and MRPT's grid come "
                         "with sparse, scikit-learn's rows with fourier / nystrom")
    args = ap.parse_args()
    kinds = [k for k in args.features.split(",") if k]
    os.makedirs(args.out, exist_ok=True)
    exe = os.path.join(args.build, "bench", "hilbert", "bench_hilbert")
    json_path = os.path.join(args.out, "cpp.json")
    subprocess.run([exe, "--data-dir", args.data_dir, "--out", args.out, "--reps",
                    str(args.reps), "--seeds", str(args.seeds), "--features", ",".join(kinds),
                    "--json", json_path],
                   check=True, stdout=sys.stderr)
    with open(json_path) as f:
        cpp = json.load(f)
    sk = sklearn_rows(os.path.join(args.out, "train.csv"), os.path.join(args.out, "test.csv"),
                      [k for k in kinds if k in SKLEARN_NAMES], args.seeds)
    load = os.getloadavg()[0]

    lines, checks = [], []
    dense = [k for k in kinds if k in SKLEARN_NAMES]
    if dense:
        lines += [
            f"# Dense feature maps beside scikit-learn (same split, gamma 2, same feature "
            f"count; load average {load:.1f})",
            "",
            "| features | sfgmp fit (s) | scikit-learn fit (s) | time sfgmp / sklearn | "
            "sfgmp CPU (s) | scikit-learn CPU (s) | CPU sfgmp / sklearn | "
            "sfgmp AUC | scikit-learn AUC | AUC sfgmp - sklearn |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for kind in dense:
            v, w = cpp["sfgmp"][kind], sk[SKLEARN_NAMES[kind]]
            lines.append(f"| {kind} ({v['n_features']}) vs {SKLEARN_NAMES[kind]} | "
                         f"{v['fit_seconds']:.3f} | {w['fit_seconds']:.3f} | "
                         f"{v['fit_seconds'] / w['fit_seconds']:.3f}x | "
                         f"{v['fit_cpu_seconds']:.3f} | {w['fit_cpu_seconds']:.3f} | "
                         f"{v['fit_cpu_seconds'] / w['fit_cpu_seconds']:.3f}x | {v['auc']:.4f} | "
                         f"{w['auc']:.4f} | {v['auc'] - w['auc']:+.4f} |")
            ours_s, theirs_s = v["auc_by_seed"], w["auc_by_seed"]
            lines.append(f"|   AUC by seed 0..{len(ours_s) - 1} | | | | | | | "
                         f"{' / '.join(f'{a:.4f}' for a in ours_s)} | "
                         f"{' / '.join(f'{a:.4f}' for a in theirs_s)} | |")
            mean_o, mean_t = float(np.mean(ours_s)), float(np.mean(theirs_s))
            lines.append(f"|   AUC mean (min) over seeds | | | | | | | {mean_o:.4f} "
                         f"({min(ours_s):.4f}) | {mean_t:.4f} ({min(theirs_s):.4f}) | "
                         f"{mean_o - mean_t:+.4f} |")
            checks.append((f"{kind}: mean AUC over {len(ours_s)} seeds >= scikit-learn's",
                           mean_o >= mean_t, f"{mean_o:.4f} vs {mean_t:.4f}"))
            checks.append((f"{kind}: fit faster than scikit-learn's",
                           v["fit_seconds"] < w["fit_seconds"],
                           f"{v['fit_seconds']:.3f} s vs {w['fit_seconds']:.3f} s"))
        lines.append("")
    if "sparse" not in kinds:
        return report(lines, checks, args.out, {"cpp": cpp, "sklearn": sk, "load_average": load})

    ours = cpp["sfgmp"]["sparse"]
    lines += [
        f"# Hilbert maps on Intel-Lab: held-out scan blocks (B = 10, every 10th), "
        f"{cpp['split']['n_test']} test points, {cpp['split']['n_train']} training points",
        "",
        "| model | fit / insert (s) | AUC | accuracy | fit time / sfgmp sparse | AUC - sfgmp sparse |",
        "|---|---:|---:|---:|---:|---:|",
    ]

    def row(name, fit, auc, acc):
        lines.append(f"| {name} | {fit:.3f} | {auc:.4f} | {acc:.4f} | "
                     f"{fit / ours['fit_seconds']:.2f}x | {auc - ours['auc']:+.4f} |")

    for kind in kinds:
        v = cpp["sfgmp"][kind]
        row(f"sfgmp {kind} ({v['n_features']} features)", v["fit_seconds"], v["auc"],
            v["accuracy"])
    for name, v in sk.items():
        row(f"scikit-learn {name}", v["fit_seconds"], v["auc"], v["accuracy"])
    for key, v in cpp.get("mrpt", {}).items():
        row(f"MRPT COccupancyGridMap2D {v['resolution'] * 100:.0f} cm (insert)",
            v["insert_seconds"], v["auc"], v["accuracy"])
    q = cpp["queries"]
    lines += ["", "| queries (points/s) | 1 thread | 2 threads | 2 / 1 |", "|---|---:|---:|---:|"]
    for label, key in (("sfgmp sparse occupancy + gradient", "sfgmp_sparse"),
                       ("MRPT 5 cm grid getPos", "mrpt_grid_5cm"),
                       ("MRPT 10 cm grid getPos", "mrpt_grid_10cm")):
        if key + "_1_thread" in q:
            a, b = q[key + "_1_thread"], q[key + "_2_threads"]
            lines.append(f"| {label} | {a:.3g} | {b:.3g} | {b / a:.2f} |")
    lines.append("")
    checks += [("AUC >= 0.95", ours["auc"] >= 0.95, f"{ours['auc']:.4f}"),
               ("fit <= 3 s", ours["fit_seconds"] <= 3.0, f"{ours['fit_seconds']:.3f} s")]
    if "mrpt" in cpp:
        g = cpp["mrpt"]["mrpt_grid_5cm"]["auc"]
        checks.append(("AUC >= MRPT 5 cm grid", ours["auc"] >= g, f"{ours['auc']:.4f} vs {g:.4f}"))
    return report(lines, checks, args.out, {"cpp": cpp, "sklearn": sk, "load_average": load})


if __name__ == "__main__":
    sys.exit(main())
