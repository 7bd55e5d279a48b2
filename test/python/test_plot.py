"""sfgmp.plot: the figures are drawn from the tools' JSON and rasters, and show what the data
say (lines are the runs' paths and traces, images cover the recorded window, legends and axes
name what is drawn)."""

import json

import numpy as np
import pytest

import sfgmp

plot = pytest.importorskip("sfgmp.plot")


def lines_by_label(ax):
    return {line.get_label(): line for line in ax.get_lines()}


def test_mean_trace_holds_the_last_value_of_a_run_that_stopped_early():
    np.testing.assert_allclose(plot.mean_trace([[0.9, 0.5, 0.2], [0.8, 0.4], []]),
                               [0.85, 0.45, 0.3])
    assert plot.mean_trace([[], []]).size == 0


def test_map_figure_covers_the_window_with_axes_colour_bar_and_title(ring_map, tmp_path):
    picture = sfgmp.render_occupancy(ring_map, ((0.0, 0.0), (6.0, 3.0)),
                                     sfgmp.RenderOptions(pixel_size=0.1))
    picture.save_png(tmp_path / "map.png")
    fig = plot.map_figure(tmp_path / "map.png", [0.0, 0.0, 6.0, 3.0], title="ring",
                          output=tmp_path / "figure.png")
    ax, bar = fig.axes  # the map and its colour bar
    (image,) = ax.get_images()
    assert image.get_extent() == [0.0, 6.0, 0.0, 3.0]
    assert image.get_array().shape[:2] == (30, 60)
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == ("x (m)", "y (m)", "ring")
    assert bar.get_ylabel() == "p(occupied)"
    assert bar.get_ylim() == (0.0, 1.0)
    assert (tmp_path / "figure.png").stat().st_size > 0
    # The command line draws the same figure.
    assert plot.main(["map", str(tmp_path / "map.png"), "--window", "0,0,6,3", "-o",
                      str(tmp_path / "cli.png")]) == 0
    assert (tmp_path / "cli.png").exists()


def test_simulation_figures_draw_the_reports_paths_and_traces(tmp_path):
    options = sfgmp.SimulationOptions(seeds=2, rkhs_support=[5, 50])
    options.sfgmp.max_iterations = 80
    options.rkhs.max_iterations = 60
    report = sfgmp.run_simulation_study(options)
    (tmp_path / "simulation.json").write_text(report.to_json())
    report.write_images(tmp_path)
    figures = plot.simulation_figures(tmp_path)
    assert sorted(figures) == ["fig1_rkhs_cost_field.png", "fig2_hilbert_map.png",
                               "fig3_rkhs_hilbert_map.png", "fig4a_sfgmp_paths.png",
                               "fig4b_convergence.png"]
    for name in figures:
        assert (tmp_path / name).stat().st_size > 0
    lo, hi = report.world.bounds.lo, report.world.bounds.hi

    ax = figures["fig1_rkhs_cost_field.png"].axes[0]
    assert ax.get_images()[0].get_extent() == [lo[0], hi[0], lo[1], hi[1]]
    final = lines_by_label(ax)["final path"]
    np.testing.assert_array_equal(np.c_[final.get_xdata(), final.get_ydata()],
                                  report.rkhs_cost.result.path)

    panels = figures["fig3_rkhs_hilbert_map.png"].axes
    assert len(panels) == 2  # one per support size
    for panel, run in zip(panels, report.rkhs_map):
        assert panel.get_title().startswith(f"N={run.support}: "
                                            f"{'success' if run.success else 'fails'}")

    ax = figures["fig4a_sfgmp_paths.png"].axes[0]
    mean = lines_by_label(ax)["mean path"]
    np.testing.assert_array_equal(np.c_[mean.get_xdata(), mean.get_ydata()],
                                  report.sfgmp_mean_path)

    ax = figures["fig4b_convergence.png"].axes[0]
    curves = lines_by_label(ax)
    np.testing.assert_array_equal(curves["mean max occupancy"].get_ydata(),
                                  report.sfgmp_mean_max_occupancy)
    np.testing.assert_array_equal(curves["P = 0.5"].get_ydata(), [0.5, 0.5])
    assert ax.get_ylim() == (0.0, 1.0)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "one seed", "mean max occupancy", "P = 0.5"]


@pytest.mark.skipif(not sfgmp.HAVE_OMPL, reason="built without the OMPL plugin")
def test_comparison_figures_draw_each_planners_paths_and_sfgmps_convergence(
        two_disc_map, two_disc_world, tmp_path):
    pairs = np.array([np.r_[two_disc_world.start, two_disc_world.goal]])
    options = sfgmp.ComparisonOptions2D(planners=["sfgmp", "rrtconnect"], repetitions=3,
                                        budget=0.2, seed=5)
    options.sfgmp.max_iterations = 60
    comparison = sfgmp.run_comparison(two_disc_map, pairs, options)
    comparison.write_figure_data(two_disc_map, tmp_path,
                                 sfgmp.FigureOptions(pixel_size=0.1, overlay_runs=2))
    data = json.loads((tmp_path / "figures.json").read_text())
    figures = plot.comparison_figures(tmp_path)
    assert sorted(figures) == ["pair_00_convergence.png", "pair_00_rrtconnect.png",
                               "pair_00_sfgmp.png"]
    runs = comparison.pairs[0].runs["sfgmp"]
    ax = figures["pair_00_sfgmp.png"].axes[0]
    b = two_disc_map.bounds
    assert ax.get_images()[0].get_extent() == [b.lo[0], b.hi[0], b.lo[1], b.hi[1]]
    paths = [np.c_[line.get_xdata(), line.get_ydata()] for line in ax.get_lines()
             if len(line.get_xdata()) > 1]
    assert len(paths) == 2  # overlay_runs
    for drawn, run in zip(paths, runs):
        np.testing.assert_array_equal(drawn, run.path)
    assert ax.get_title().startswith("pair 00: SFGMP, 2 runs, max occupancy ")
    ax = figures["pair_00_convergence.png"].axes[0]
    curves = lines_by_label(ax)
    # The mean over runs of max occupancy per iteration (a run that stopped holds its value).
    traces = [r.max_occupancy_trace for r in runs]
    longest = max(len(t) for t in traces)
    expected = np.mean([list(t) + [t[-1]] * (longest - len(t)) for t in traces], axis=0)
    np.testing.assert_allclose(curves["SFGMP"].get_ydata(), expected, rtol=0, atol=1e-15)
    rrt = comparison.pairs[0].stats["rrtconnect"].max_occupancy_mean
    np.testing.assert_allclose(curves["RRT-Connect (mean)"].get_ydata(), [rrt, rrt])
    assert data["pairs"][0]["planners"]["sfgmp"]["runs"] == 3
