"""Figures with axes, colour bars, legends and text (matplotlib), drawn from what the tools write.

The C++ side paints only rasters (the occupancy of a map, one pixel per cell, viridis) and writes
JSON; this module turns them into the paper's figures, the same in a notebook and in
``scripts/reproduce.sh``:

* :func:`map_figure` -- a map raster (``sfgmp render``) with axes in metres and a colour bar;
* :func:`simulation_figures` -- Figs. 1-4 of the §IV-A study from ``sfgmp simulate --out DIR``
  (``simulation.json``, ``hilbert_map.png``, ``cost_field.png``);
* :func:`comparison_figures` -- Fig. 6 (paths per planner, SFGMP's convergence) from
  ``sfgmp compare --out DIR`` (``figures.json``, ``map.png``).

Every function returns the matplotlib figures it made (``matplotlib.figure.Figure``, outside
pyplot: no window, no global state) and, given a folder, saves them there as PNG. From the
shell::

    python3 -m sfgmp.plot simulation DIR
    python3 -m sfgmp.plot compare DIR [--all-pairs]
    python3 -m sfgmp.plot map MAP.png --window=xmin,ymin,xmax,ymax [--title T] -o FIGURE.png
"""

import argparse
import json
import math
import os

import numpy as np

# One colour per planner (SFGMP cyan as in the paper); the start is a star, the goal a pentagon.
PLANNER_COLOURS = {
    "sfgmp": "#00e6ff",
    "rrtstar": "#e62828",
    "prmstar": "#28c83c",
    "rkhs": "#e63ce6",
    "rrtconnect": "#ff9600",
}


def _figure(figsize, ncols=0):
    """A figure outside pyplot (no window, no global state, any number of them) and its axes:
    one Axes, or a list of `ncols` side by side."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    if ncols:
        return fig, list(fig.subplots(1, ncols, squeeze=False)[0])
    return fig, fig.subplots()


def _read_image(path):
    import matplotlib.image

    return matplotlib.image.imread(os.fspath(path))


def show_map(ax, image, bounds, colour_bar=True):
    """Draws a map raster on `ax` with its extent in metres.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    image : str, os.PathLike or ndarray (H, W, 3)
        The PNG written by ``sfgmp render`` / ``render_occupancy(...).save_png``, or its pixels.
    bounds : sequence of 4 floats
        ``xmin, ymin, xmax, ymax`` of the window the raster covers (m).
    colour_bar : bool
        Add the occupancy scale (viridis, p from 0 to 1) beside the axes.

    Returns
    -------
    matplotlib.image.AxesImage
    """
    pixels = image if isinstance(image, np.ndarray) else _read_image(image)
    xmin, ymin, xmax, ymax = (float(v) for v in bounds)
    shown = ax.imshow(pixels, extent=(xmin, xmax, ymin, ymax), origin="upper",
                      interpolation="nearest")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    if colour_bar:
        import matplotlib.cm
        import matplotlib.colors

        scale = matplotlib.cm.ScalarMappable(norm=matplotlib.colors.Normalize(0, 1),
                                             cmap="viridis")
        ax.figure.colorbar(scale, ax=ax, label="p(occupied)", fraction=0.046, pad=0.04)
    return shown


def _polyline(ax, points, **style):
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points):
        ax.plot(points[:, 0], points[:, 1], **style)


def _start_goal(ax, start, goal, colour):
    ax.plot(*start, marker="*", markersize=14, color=colour, markeredgecolor="black",
            linestyle="none", label="start")
    ax.plot(*goal, marker="p", markersize=12, color=colour, markeredgecolor="black",
            linestyle="none", label="goal")


def _world_outlines(ax, world):
    """Obstacle outlines (dashed white) from simulation.json's world."""
    for cx, cy, r in world.get("discs", []):
        t = np.linspace(0.0, 2.0 * math.pi, 97)
        ax.plot(cx + r * np.cos(t), cy + r * np.sin(t), "--", color="white", linewidth=0.8)
    for cx, cy, hx, hy in world.get("boxes", []):
        xs = [cx - hx, cx + hx, cx + hx, cx - hx, cx - hx]
        ys = [cy - hy, cy - hy, cy + hy, cy + hy, cy - hy]
        ax.plot(xs, ys, "--", color="white", linewidth=0.8)


def _save(figures, folder):
    if folder is None:
        return
    os.makedirs(folder, exist_ok=True)
    for name, fig in figures.items():
        fig.savefig(os.path.join(folder, name), dpi=120, bbox_inches="tight")


def map_figure(image, bounds, title=None, output=None):
    """A map raster with axes in metres, a colour bar and a title.

    Parameters
    ----------
    image : str, os.PathLike or ndarray (H, W, 3)
    bounds : sequence of 4 floats
        The raster's window ``xmin, ymin, xmax, ymax`` (``sfgmp render --json`` prints it).
    title : str, optional
    output : str or os.PathLike, optional
        Where to save the figure (PNG).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure((9, 7))
    show_map(ax, image, bounds)
    if title:
        ax.set_title(title)
    if output is not None:
        fig.savefig(os.fspath(output), dpi=120, bbox_inches="tight")
    return fig


def _convergence_frame(ax, title, threshold_colour):
    """The P = 0.5 line, axes, title and legend of a convergence plot."""
    ax.axhline(0.5, color=threshold_colour, linestyle="--", label="P = 0.5")
    ax.set_ylim(0, 1)
    ax.set_xlabel("iteration")
    ax.set_ylabel("max occupancy along the path")
    ax.set_title(title)
    ax.legend()


def mean_trace(traces):
    """The mean over runs of max occupancy per iteration; a run that stopped early holds its
    last value (runs without a trace are left out). Empty when no run has a trace."""
    traces = [list(t) for t in traces if len(t)]
    if not traces:
        return np.zeros(0)
    longest = max(len(t) for t in traces)
    padded = np.array([t + [t[-1]] * (longest - len(t)) for t in traces], dtype=float)
    return padded.mean(axis=0)


def simulation_figures(folder, output=None):
    """Figs. 1-4 of the §IV-A simulation study from ``sfgmp simulate --out FOLDER``.

    Parameters
    ----------
    folder : str or os.PathLike
        Holds simulation.json and the map images it names.
    output : str or os.PathLike, optional
        Where to save the figures (default: `folder`); pass False to save nothing.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        fig1_rkhs_cost_field.png, fig2_hilbert_map.png, fig3_rkhs_hilbert_map.png,
        fig4a_sfgmp_paths.png, fig4b_convergence.png.
    """
    folder = os.fspath(folder)
    with open(os.path.join(folder, "simulation.json")) as f:
        report = json.load(f)
    world = report["world"]
    bounds = world["bounds"]
    images = report["images"]
    hilbert = os.path.join(folder, images["hilbert_map"])
    cost = os.path.join(folder, images["cost_field"])
    start, goal = world["start"], world["goal"]
    figures = {}

    fig, ax = _figure((8, 7))  # Fig. 1
    show_map(ax, cost, bounds)
    _world_outlines(ax, world)
    rkhs = report["rkhs_cost_field"]
    for k, it in enumerate(rkhs.get("iterates", [])):
        _polyline(ax, it, color="white", linewidth=0.8, alpha=0.5,
                  label="iterates" if k == 0 else None)
    _polyline(ax, rkhs["path"], color="cyan", linewidth=2.5, label="final path")
    _start_goal(ax, start, goal, "red")
    ax.set_title(f"Fig. 1: RKHS (N={rkhs['support']}) on the cost field (Eq. 19)")
    ax.legend(loc="lower right", fontsize=8)
    figures["fig1_rkhs_cost_field.png"] = fig

    fig, ax = _figure((8, 7))  # Fig. 2
    show_map(ax, hilbert, bounds)
    data = np.asarray(report.get("training_data", []), dtype=float).reshape(-1, 3)
    for label, colour, name in ((1, "red", "occupied"), (0, "blue", "free")):
        pts = data[data[:, 2] == label]
        ax.plot(pts[:, 0], pts[:, 1], ".", markersize=1.5, color=colour, alpha=0.5,
                label=f"training points: {name}")
    _world_outlines(ax, world)
    _start_goal(ax, start, goal, "red")
    ax.set_title("Fig. 2: Hilbert map of the world")
    ax.legend(loc="lower right", fontsize=8, markerscale=6)
    figures["fig2_hilbert_map.png"] = fig

    runs = report["rkhs_hilbert_map"]  # Fig. 3: one panel per support size
    fig, axes = _figure((4.5 * max(1, len(runs)), 4.8), ncols=max(1, len(runs)))
    for ax, run in zip(axes, runs):
        show_map(ax, hilbert, bounds, colour_bar=False)
        _world_outlines(ax, world)
        _polyline(ax, run["path"], color="cyan", linewidth=2.5)
        _start_goal(ax, start, goal, "cyan")
        verdict = "success" if run["success"] else "fails"
        ax.set_title(f"N={run['support']}: {verdict}, max p "
                     f"{run['on_hilbert_map']['max_occupancy']:.2f}")
    fig.suptitle("Fig. 3: RKHS (Marinho et al. 2016) on the Hilbert map")
    figures["fig3_rkhs_hilbert_map.png"] = fig

    sfgmp_runs = report["sfgmp"]  # Fig. 4a
    fig, ax = _figure((8, 7))
    show_map(ax, hilbert, bounds)
    _world_outlines(ax, world)
    for k, run in enumerate(sfgmp_runs):
        _polyline(ax, run["path"], color="white", linewidth=1.0, alpha=0.6,
                  label="one seed" if k == 0 else None)
    _polyline(ax, report["sfgmp_mean_path"].get("path", []), color="cyan", linewidth=3.0,
              label="mean path")
    _start_goal(ax, start, goal, "cyan")
    ax.set_title(f"Fig. 4a: SFGMP on the Hilbert map, {len(sfgmp_runs)} seeds; "
                 f"{report['sfgmp_successes']} succeed")
    ax.legend(loc="lower right", fontsize=8)
    figures["fig4a_sfgmp_paths.png"] = fig

    fig, ax = _figure((8, 5))  # Fig. 4b
    for k, run in enumerate(sfgmp_runs):
        trace = run["trace"]
        ax.plot(trace["iteration"], trace["max_occupancy"], color="0.75", linewidth=0.8,
                label="one seed" if k == 0 else None)
    mean = np.asarray(report["sfgmp_mean_max_occupancy"], dtype=float)
    ax.plot(np.arange(len(mean)), mean, color="tab:blue", linewidth=2,
            label="mean max occupancy")
    _convergence_frame(ax, f"Fig. 4b: SFGMP convergence (mean over {len(sfgmp_runs)} seeds)",
                       "tab:red")
    figures["fig4b_convergence.png"] = fig

    _save(figures, folder if output is None else (output or None))
    return figures


def _mean_std(mean, std, unit=""):
    if mean is None:
        return "-"
    return f"{mean:.2f} ± {std:.2f}{unit}"


def comparison_figures(folder, output=None):
    """Fig. 6 from ``sfgmp compare --out FOLDER`` (or ``Comparison2D.write_figure_data``).

    Parameters
    ----------
    folder : str or os.PathLike
        Holds figures.json and the map image it names.
    output : str or os.PathLike, optional
        Where to save the figures (default: `folder`); pass False to save nothing.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        For each pair i in figures.json: pair_<i>_<planner>.png (the map with that planner's
        paths, Fig. 6a-c) and, when SFGMP ran, pair_<i>_convergence.png (SFGMP's mean max
        occupancy per iteration beside every other planner's mean, Fig. 6d).
    """
    folder = os.fspath(folder)
    with open(os.path.join(folder, "figures.json")) as f:
        data = json.load(f)
    image = _read_image(os.path.join(folder, data["image"]))
    names = data["display_names"]
    figures = {}
    for pair in data["pairs"]:
        index = f"{pair['index']:02d}"
        for planner in data["planners"]:
            q = pair["planners"][planner]
            fig, ax = _figure((9, 7))
            show_map(ax, image, data["bounds"])
            colour = PLANNER_COLOURS.get(planner, "orange")
            for k, path in enumerate(q["paths"]):
                _polyline(ax, path, color=colour, linewidth=2, alpha=0.85,
                          label=names[planner] if k == 0 else None)
            _start_goal(ax, pair["start"], pair["goal"], "white")
            ax.set_title(f"pair {index}: {names[planner]}, {len(q['paths'])} runs, max occupancy "
                         f"{_mean_std(q['max_occupancy_mean'], q['max_occupancy_std'])}, length "
                         f"{_mean_std(q['length_mean'], q['length_std'], ' m')}", fontsize=10)
            ax.legend(loc="lower right", fontsize=8)
            figures[f"pair_{index}_{planner}.png"] = fig
        if "sfgmp" not in pair["planners"]:
            continue
        sfgmp_runs = pair["planners"]["sfgmp"]
        mean = mean_trace(sfgmp_runs["max_occupancy_traces"])
        fig, ax = _figure((8, 5))
        ax.plot(np.arange(len(mean)), mean, color="tab:blue", linewidth=2, label="SFGMP")
        for planner in data["planners"]:
            v = pair["planners"][planner]["max_occupancy_mean"]
            if planner == "sfgmp" or v is None:
                continue
            ax.axhline(v, color=PLANNER_COLOURS.get(planner, "orange"), linestyle="--",
                       label=f"{names[planner]} (mean)")
        _convergence_frame(ax, f"pair {index}: SFGMP convergence (mean of "
                               f"{len(sfgmp_runs['max_occupancy_traces'])} runs)", "0.5")
        figures[f"pair_{index}_convergence.png"] = fig
    _save(figures, folder if output is None else (output or None))
    return figures


def _window(text):
    values = [float(v) for v in text.split(",")]
    if len(values) != 4:
        raise argparse.ArgumentTypeError(f"'{text}' is not xmin,ymin,xmax,ymax")
    return values


def main(argv=None):
    """``python3 -m sfgmp.plot``: the figures of a results folder (see the module docstring)."""
    parser = argparse.ArgumentParser(prog="python3 -m sfgmp.plot", description=__doc__.split(
        "\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="what", required=True)
    sim = sub.add_parser("simulation", help="Figs. 1-4 from `sfgmp simulate --out DIR`")
    sim.add_argument("folder")
    comp = sub.add_parser("compare", help="Fig. 6 from `sfgmp compare --out DIR`")
    comp.add_argument("folder")
    one = sub.add_parser("map", help="a map raster (`sfgmp render`) with axes and colour bar")
    one.add_argument("image")
    one.add_argument("--window", type=_window, required=True,
                     help="xmin,ymin,xmax,ymax of the raster (m; `sfgmp render --json`)")
    one.add_argument("--title")
    one.add_argument("-o", "--output", required=True)
    args = parser.parse_args(argv)
    if args.what == "simulation":
        made = simulation_figures(args.folder)
    elif args.what == "compare":
        made = comparison_figures(args.folder)
    else:
        map_figure(args.image, args.window, args.title, args.output)
        made = {os.path.basename(args.output): None}
    print(f"sfgmp.plot: wrote {len(made)} figure(s): {', '.join(sorted(made))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
