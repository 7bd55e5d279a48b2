#!/usr/bin/env python3
"""MRPT's own applications (Debian ``mrpt-apps``) on the Intel-Lab log with the plugin preloaded,
the Hilbert map beside MRPT's occupancy grid in the same run.

1. ``sfgmp convert`` writes the inputs: the training scans as a ``.simplemap`` (blocks of 10,
   every 10th held out, as bench_localization builds its maps), the whole log as rawlogs in both
   MRPT formats (observations; actions / sensory frames), and the log's poses as the ground truth.
2. ``pf-localization`` (``LD_PRELOAD=libsfgmp_mrpt.so``) on the observations rawlog, the map set
   built from the ``.simplemap`` holding either a ``hilbertMap`` or an ``occupancyGrid`` (5 cm),
   the same particles, PF options and odometry noise. Two initialisations:
   ``init_PDF_mode=1`` (uniform in a 1 m x 1 m x 20 degree box around the first pose) and
   ``init_PDF_mode=0`` (uniform over the *free cells of a grid* inside that box: MRPT's
   ``resetUniformFreeSpace`` takes a ``COccupancyGridMap2D``, so the Hilbert run declares a grid
   with ``enableObservationLikelihood=false`` beside it -- the grid gives the free space, the
   Hilbert map alone the likelihood). Figures: poses tracked within 0.3 m of the log's, mean
   position error, mean time per filter step.
3. ``rbpf-slam`` (PF_algorithm 3, 20 particles) on the actions rawlog with a ``hilbertMap`` or an
   ``occupancyGrid`` only; its estimated path (which starts at the origin) is moved onto the log's
   first pose and compared pose by pose. The observations-only rawlog is also run and whatever
   MRPT does with it is reported (MRPT 2.5.8's rbpf-slam crashes on it for both maps).

Every figure is printed beside the grid's from the same run (table + JSON); the load average is
recorded. Usage: mrpt_apps.py [--build build] [--data-dir DIR] [--work DIR] [--particles 1000]
                              [--skip-rbpf] [--json FILE]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

BOX = {"min_x": -16, "max_x": 22, "min_y": -28, "max_y": 10}  # the log's returns, 5 cm margin


def data_dir(explicit):
    if explicit:
        return explicit
    if os.environ.get("SFGMP_DATA"):
        return os.environ["SFGMP_DATA"]
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared",
                        "datasets")


def log_poses(log):
    """(timestamp, x, y, theta) of every FLASER line (the corrected laser poses)."""
    poses = []
    with open(log) as f:
        for line in f:
            t = line.split()
            if not t or t[0] != "FLASER":
                continue
            n = int(t[1])
            x, y, th = (float(v) for v in t[2 + n:5 + n])
            poses.append((float(t[8 + n]), x, y, th))
    return poses


def map_block(section, kinds, grid_likelihood=True):
    lines = []
    if "hilbert" in kinds:
        lines.append("hilbertMap_count=1")
    lines.append("occupancyGrid_count=%d" % (1 if "grid" in kinds else 0))
    lines.append("")
    if "hilbert" in kinds:
        lines.append("[%s_hilbertMap_00_creationOpts]" % section)
        lines += ["%s=%s" % kv for kv in BOX.items()]
        lines.append("")
    if "grid" in kinds:
        lines.append("[%s_occupancyGrid_00_creationOpts]" % section)
        lines += ["%s=%s" % kv for kv in BOX.items()]
        lines.append("resolution=0.05")
        if not grid_likelihood:
            lines.append("enableObservationLikelihood=false")
        lines += ["", "[%s_occupancyGrid_00_insertOpts]" % section, "maxDistanceInsertion=40", ""]
    return "\n".join(lines)


def pf_ini(name, rawlog, kinds, init_mode, first, particles, grid_likelihood=True):
    _, x, y, th = first
    return f"""[LocalizationExperiment]
map_file=train.simplemap
rawlog_file={rawlog}
logOutput_dir=out_{name}
ground_truth_path_file=gt.txt
particles_count={particles}
init_PDF_mode={init_mode}
init_PDF_min_x={x - 0.5}
init_PDF_max_x={x + 0.5}
init_PDF_min_y={y - 0.5}
init_PDF_max_y={y + 0.5}
init_PDF_min_yaw_deg={math.degrees(th) - 10}
init_PDF_max_yaw_deg={math.degrees(th) + 10}
SAVE_STATS_ONLY=true
3DSceneFrequency=-1
experimentRepetitions=1

[DummyOdometryParams]
minStdXY=0.04
minStdPHI=2.0

[PF_options]
PF_algorithm=0
resamplingMethod=3
adaptiveSampleSize=0
BETA=0.5
sampleSize=1
pfAuxFilterOptimal_MaximumSearchSamples=10
powFactor=1
max_loglikelihood_dyn_range=15
pfAuxFilterStandard_FirstStageWeightsMonteCarlo=0
pfAuxFilterOptimal_MLE=0

[KLD_options]

[MetricMap]
{map_block("MetricMap", kinds, grid_likelihood)}
"""


def rbpf_ini(name, rawlog, kind):
    grid_opts = """
[MappingApplication_occupancyGrid_00_insertOpts]
maxDistanceInsertion=30
maxOccupancyUpdateCertainty=0.54
considerInvalidRangesAsFreeSpace=1
wideningBeamsWithDistance=1

[MappingApplication_occupancyGrid_00_likelihoodOpts]
likelihoodMethod=4
LF_decimation=4
LF_stdHit=0.05
LF_maxCorrsDistance=0.50
LF_zHit=0.999
LF_zRandom=0.001
LF_maxRange=30
enableLikelihoodCache=1
""" if kind == "grid" else ""
    block = map_block("MappingApplication", [kind])
    if kind == "grid":  # the insertOpts come with the grid's own RBPF settings below
        block = block.split("[MappingApplication_occupancyGrid_00_insertOpts]")[0]
    return f"""[MappingApplication]
rawlog_file={rawlog}
rawlog_offset=0
logOutput_dir=rbpf_{name}
LOG_FREQUENCY=0
GENERATE_LOG_JOINT_H=0
GENERATE_LOG_INFO=0
SAVE_MAP_IMAGES=0
SAVE_3D_SCENE=0
SAVE_POSE_LOG=0
SAVE_ENOSE_READINGS=0
CAMERA_3DSCENE_FOLLOWS_ROBOT=0
SHOW_PROGRESS_IN_WINDOW=0
insertionLinDistance=0.5
insertionAngDistance_deg=25.0
localizeLinDistance=0.5
localizeAngDistance_deg=25.0
verbosity_level=INFO
PF_algorithm=3
adaptiveSampleSize=0
resamplingMethod=0
sampleSize=20
BETA=0.50
max_loglikelihood_dyn_range=20
powFactor=0.001
pfAuxFilterOptimal_MaximumSearchSamples=600
pfOptimalProposal_mapSelection=0
likelihoodMapSelection=-1
KLD_maxSampleSize=150
KLD_minSampleSize=15
KLD_binSize_XY=0.03
KLD_binSize_PHI_deg=1
KLD_delta=0.001
KLD_epsilon=0.5
{block}
{grid_opts}"""


def run_app(work, plugin, app, name, ini_text, timeout):
    path = os.path.join(work, name + ".ini")
    with open(path, "w") as f:
        f.write(ini_text)
    env = dict(os.environ, LD_PRELOAD=plugin)
    t0 = time.perf_counter()
    with open(os.path.join(work, name + ".log"), "w") as out:
        try:
            p = subprocess.run([app, name + ".ini"], cwd=work, env=env, stdin=subprocess.DEVNULL,
                               stdout=out, stderr=subprocess.STDOUT, timeout=timeout)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
    return rc, time.perf_counter() - t0


def read_column(path):
    with open(path) as f:
        return [float(line.split()[0]) for line in f if line.strip() and line[0] != "%"]


def pf_figures(work, name, rc, wall):
    row = {"exit": rc, "wall_seconds": wall}
    d = [e for e in os.listdir(work) if e.startswith("out_" + name + "_0")]
    if rc != 0 or not d:
        return row
    err = read_column(os.path.join(work, d[0], "GT_error.txt"))
    times = read_column(os.path.join(work, d[0], "exec_times.txt"))
    row.update(poses=len(err), within_0_3m=sum(e < 0.3 for e in err),
               mean_error_m=sum(err) / len(err), max_error_m=max(err),
               seconds_per_step=sum(times) / len(times))
    return row


def compose(a, b):
    x, y, t = a
    return (x + math.cos(t) * b[0] - math.sin(t) * b[1],
            y + math.sin(t) * b[0] + math.cos(t) * b[1], t + b[2])


def rbpf_figures(work, name, rc, wall, gt):
    row = {"exit": rc, "wall_seconds": wall}
    path = os.path.join(work, "rbpf_" + name, "log_estimated_path.txt")
    if rc != 0 or not os.path.exists(path):
        return row
    by_time = {round(t, 4): (x, y, th) for t, x, y, th in gt}
    pairs = []  # (estimate, truth)
    with open(path) as f:
        for line in f:
            v = line.split()
            if len(v) < 8 or v[0].startswith("%"):
                continue
            truth = by_time.get(round(float(v[7]), 4))
            if truth is not None:
                pairs.append(((float(v[1]), float(v[2]), float(v[4])), truth))
    if not pairs:
        return row
    # The estimate starts at the origin: put it on the log's first pose ...
    first = [compose(gt[0][1:], e) for e, _ in pairs]
    # ... and, as the absolute trajectory error does, on the rigid motion that fits it best.
    n = len(pairs)
    ex, ey = sum(e[0] for e, _ in pairs) / n, sum(e[1] for e, _ in pairs) / n
    tx, ty = sum(t[0] for _, t in pairs) / n, sum(t[1] for _, t in pairs) / n
    dot = sum((e[0] - ex) * (t[0] - tx) + (e[1] - ey) * (t[1] - ty) for e, t in pairs)
    cross = sum((e[0] - ex) * (t[1] - ty) - (e[1] - ey) * (t[0] - tx) for e, t in pairs)
    a = math.atan2(cross, dot)
    c, s = math.cos(a), math.sin(a)
    best = [(tx + c * (e[0] - ex) - s * (e[1] - ey), ty + s * (e[0] - ex) + c * (e[1] - ey))
            for e, _ in pairs]

    def errors(est):
        return [math.hypot(p[0] - t[0], p[1] - t[1]) for p, (_, t) in zip(est, pairs)]

    e1, e2 = errors(first), errors(best)
    row.update(poses=n, mean_error_m=sum(e1) / n, final_error_m=e1[-1],
               within_0_3m=sum(e < 0.3 for e in e1), ate_mean_m=sum(e2) / n,
               ate_rmse_m=math.sqrt(sum(e * e for e in e2) / n))
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default="build", help="build directory (sfgmp CLI and plugin)")
    ap.add_argument("--data-dir", default="", help="dataset directory (default: $SFGMP_DATA, "
                    "else ../shared/datasets)")
    ap.add_argument("--work", default="mrpt_apps_work", help="scratch directory (recreated)")
    ap.add_argument("--particles", type=int, default=1000, help="pf-localization particles")
    ap.add_argument("--skip-rbpf", action="store_true", help="pf-localization only")
    ap.add_argument("--timeout", type=float, default=1800, help="seconds per application run")
    ap.add_argument("--json", default="", help="also write the figures here")
    a = ap.parse_args()

    sfgmp = os.path.abspath(os.path.join(a.build, "apps", "sfgmp"))
    plugin = os.path.abspath(os.path.join(a.build, "plugins", "mrpt", "libsfgmp_mrpt.so"))
    log = os.path.join(data_dir(a.data_dir), "intel", "intel.gfs.log")
    for f, what in ((sfgmp, "the sfgmp CLI"), (plugin, "the MRPT plugin"), (log, "the Intel log")):
        if not os.path.exists(f):
            sys.exit(f"mrpt_apps.py: {what} not found: {f}")
    for app in ("pf-localization", "rbpf-slam"):
        if not shutil.which(app):
            sys.exit(f"mrpt_apps.py: {app} not found (Debian package mrpt-apps)")
    work = os.path.abspath(a.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    def convert(*args):
        subprocess.run([sfgmp, "convert", log, "-q", *args], cwd=work, check=True)

    convert("-o", "train.simplemap", "--holdout-every", "10", "--test-out", "test.hds")
    convert("-o", "intel_obs.rawlog", "--rawlog-format", "observations")
    convert("-o", "intel_actions.rawlog", "--rawlog-format", "actions")
    gt = log_poses(log)
    with open(os.path.join(work, "gt.txt"), "w") as f:
        for t, x, y, th in gt:
            f.write(f"{t:.6f} {x:.6f} {y:.6f} {th:.6f}\n")

    report = {"load_average_start": os.getloadavg(), "particles": a.particles,
              "pf_localization": {}, "rbpf_slam": {}}
    pf_runs = [("hilbert", ["hilbert"], 1, True), ("grid", ["grid"], 1, True),
               ("hilbert_free_space_init", ["hilbert", "grid"], 0, False),
               ("grid_free_space_init", ["grid"], 0, True)]
    for name, kinds, mode, grid_lik in pf_runs:
        ini = pf_ini(name, "intel_obs.rawlog", kinds, mode, gt[0], a.particles, grid_lik)
        rc, wall = run_app(work, plugin, "pf-localization", name, ini, a.timeout)
        report["pf_localization"][name] = pf_figures(work, name, rc, wall)
        print(name, report["pf_localization"][name], file=sys.stderr)
    if not a.skip_rbpf:
        for name, rawlog, kind in (("hilbert_actions", "intel_actions.rawlog", "hilbert"),
                                   ("grid_actions", "intel_actions.rawlog", "grid"),
                                   ("hilbert_observations", "intel_obs.rawlog", "hilbert"),
                                   ("grid_observations", "intel_obs.rawlog", "grid")):
            rc, wall = run_app(work, plugin, "rbpf-slam", name, rbpf_ini(name, rawlog, kind),
                               a.timeout)
            report["rbpf_slam"][name] = rbpf_figures(work, name, rc, wall, gt)
            print(name, report["rbpf_slam"][name], file=sys.stderr)
    report["load_average_end"] = os.getloadavg()

    def cell(row, key, fmt):
        return fmt % row[key] if key in row else "exit %s" % row["exit"]

    print("pf-localization, %d particles, %d poses (load %.1f -> %.1f)" %
          (a.particles, len(gt), report["load_average_start"][0], report["load_average_end"][0]))
    print("| run | map | within 0.3 m | mean error (m) | s per step |")
    print("| --- | --- | --- | --- | --- |")
    for base in ("", "_free_space_init"):
        for kind in ("hilbert", "grid"):
            r = report["pf_localization"][kind + base]
            print("| init %s | %s | %s | %s | %s |" % (
                "free space" if base else "box", kind, cell(r, "within_0_3m", "%d"),
                cell(r, "mean_error_m", "%.3f"), cell(r, "seconds_per_step", "%.4f")))
    if report["rbpf_slam"]:
        print("\nrbpf-slam (PF_algorithm 3, 20 particles)")
        print("| rawlog | map | mean error from the first pose (m) | final (m) | ATE mean (m) "
              "| wall s |")
        print("| --- | --- | --- | --- | --- | --- |")
        for fmt in ("actions", "observations"):
            for kind in ("hilbert", "grid"):
                r = report["rbpf_slam"][kind + "_" + fmt]
                print("| %s | %s | %s | %s | %s | %.0f |" % (
                    fmt, kind, cell(r, "mean_error_m", "%.3f"), cell(r, "final_error_m", "%.3f"),
                    cell(r, "ate_mean_m", "%.3f"), r["wall_seconds"]))
    text = json.dumps(report, indent=2)
    print(text)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
