"""GP paths, SFGMP, RKHS and (when built) the OMPL baselines through the Python API."""

import os

import numpy as np
import pytest

import sfgmp


def test_gp_path_derivatives_match_finite_differences():
    opts = sfgmp.GPPathOptions2D(kernel=sfgmp.PathKernel(length_scale=0.2))
    gp = sfgmp.GPPath2D([0.0, 0.0], [4.0, 2.0], opts)
    gp.condition([0.3, 0.7], [[1.0, 2.0], [3.0, -1.0]], noise=1e-4)
    t = np.linspace(0.05, 0.95, 19)
    value, d1, d2 = gp.evaluate(t)
    np.testing.assert_array_equal(value, gp(t))
    h = 1e-5
    np.testing.assert_allclose(d1, (gp(t + h) - gp(t - h)) / (2 * h), atol=1e-5)
    np.testing.assert_allclose(d2, (gp.evaluate(t + h)[1] - gp.evaluate(t - h)[1]) / (2 * h),
                               atol=1e-4)
    assert gp(0.5).shape == (2,)
    assert gp.variance(0.5).shape == (2, 2) and gp.variance(t).shape == (19, 2, 2)


def test_gp_path_conditioning_reproduces_observations():
    gp = sfgmp.GPPath3D([0, 0, 0], [1, 1, 1])
    np.testing.assert_allclose(gp(0.25), [0.25, 0.25, 0.25], atol=1e-12)  # the prior line
    obs_t = np.array([0.2, 0.5, 0.8])
    obs = np.array([[0.0, 1.0, 0.0], [2.0, 0.0, 1.0], [1.0, 1.0, -1.0]])
    gp.condition(obs_t, obs, noise=1e-10)
    np.testing.assert_allclose(gp(obs_t), obs, atol=1e-6)
    assert gp.num_terms == 3
    # Derivative observations hold the slope.
    gp.condition([0.0], [[5.0, 0.0, 0.0]], noise=1e-10, derivative=True)
    np.testing.assert_allclose(gp.evaluate(0.0)[1], [5.0, 0.0, 0.0], atol=1e-5)
    with pytest.raises(ValueError, match="outside"):
        gp(1.5)
    with pytest.raises(ValueError, match="values"):
        gp.condition([0.1, 0.2], [[1.0, 2.0, 3.0]])
    poly = sfgmp.GPPath2D.from_polyline(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]))
    np.testing.assert_allclose(poly(np.array([0.0, 1.0])), [[0, 0], [2, 0]], atol=1e-6)
    assert poly.polyline(11).shape == (11, 2)
    assert poly.length() > 2 * np.sqrt(2) * 0.95


def test_sfgmp_plans_around_obstacles(world_map, fixture_world):
    options = sfgmp.SfgmpOptions2D(seed=4)
    planner = sfgmp.SfgmpPlanner2D(world_map, options)
    result = planner.solve(fixture_world.start, fixture_world.goal)
    assert isinstance(result, sfgmp.SfgmpResult2D)
    assert result.status == sfgmp.PlannerStatus.exact_solution, result
    assert result.success and result.metrics.max_occupancy < 0.5
    path = result.path
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) > 10
    np.testing.assert_allclose(path[0], fixture_world.start, atol=1e-6)
    np.testing.assert_allclose(path[-1], fixture_world.goal, atol=1e-6)
    # The straight line crosses the disc; the planned path keeps out of every obstacle.
    straight = sfgmp.evaluate_path(world_map, np.array([fixture_world.start, fixture_world.goal]))
    assert straight.max_occupancy > 0.5
    assert np.all(fixture_world.signed_distance(path) > 0)
    # The trace records every iteration and the final figures.
    assert len(result.trace) == result.iterations > 0
    arrays = result.trace_arrays()
    assert arrays["max_occupancy"].shape == (result.iterations,)
    assert arrays["max_occupancy"][-1] < 0.5
    # The GP path is queryable and agrees with the polyline at its ends.
    np.testing.assert_allclose(result.gp(np.array([0.0, 1.0])), path[[0, -1]], atol=1e-6)
    assert str(result.status) == "exact_solution"
    assert result.status.has_path


def test_sfgmp_same_seed_same_path(world_map, fixture_world):
    run = lambda seed: sfgmp.plan(world_map, fixture_world.start, fixture_world.goal,
                                  sfgmp.SfgmpOptions2D(seed=seed, max_iterations=60))
    a, b, c = run(1), run(1), run(2)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.iterations == b.iterations
    assert not np.array_equal(a.path, c.path)


def test_sfgmp_callback_and_initial_path(world_map, fixture_world):
    records = []
    initial = np.array([fixture_world.start, [3.0, 3.6], fixture_world.goal])
    result = sfgmp.plan(world_map, fixture_world.start, fixture_world.goal,
                        sfgmp.SfgmpOptions2D(seed=0, max_iterations=20), initial=initial,
                        callback=lambda rec, gp: records.append((rec.iteration, gp(0.5))))
    assert [r[0] for r in records] == list(range(result.iterations))
    # The path starts from the detour through (3, 3.6), far from the straight line's midpoint.
    assert np.linalg.norm(records[0][1] - np.array([3.0, 2.0])) > 1.0

    def failing(rec, gp):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        sfgmp.plan(world_map, fixture_world.start, fixture_world.goal, callback=failing)


def test_planner_argument_errors(world_map, fixture_world):
    planner = sfgmp.SfgmpPlanner2D(world_map)
    with pytest.raises(ValueError, match="start"):
        planner.solve([np.nan, 1.0], fixture_world.goal)
    with pytest.raises(ValueError, match="goal must have shape"):
        planner.solve(fixture_world.start, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError):
        planner.solve([-50.0, 1.0], fixture_world.goal)  # outside the bounds
    with pytest.raises(ValueError):
        sfgmp.SfgmpPlanner2D(world_map, sfgmp.SfgmpOptions2D(batch_size=0))
    # An occupied goal is an outcome, not an error.
    result = planner.solve(fixture_world.start, [3.0, 2.25])  # the disc's centre
    assert result.status == sfgmp.PlannerStatus.invalid_goal
    assert result.path.shape == (0, 2) and not result.status.has_path


def test_sfgmp_options_fields():
    o = sfgmp.SfgmpOptions2D(lambda_=0.01, body_points=sfgmp.disc_footprint(0.2, 6))
    assert o.lambda_ == 0.01
    assert o.body_points.shape == (7, 2)
    np.testing.assert_array_equal(o.preconditioner, np.eye(2))
    assert o.start_heading is None
    o.start_heading = [1.0, 0.0]
    np.testing.assert_array_equal(o.start_heading, [1.0, 0.0])
    o.path.kernel.length_scale = 0.3  # nested options are edited in place
    assert o.path.kernel.length_scale == 0.3
    with pytest.raises(ValueError, match="preconditioner"):
        o.preconditioner = np.eye(3)
    assert "lambda_=" in repr(o)


def test_rkhs_on_the_cost_field(fixture_world):
    field = sfgmp.DistanceCostField2D(fixture_world)
    result = sfgmp.plan(field, fixture_world.start, fixture_world.goal,
                        sfgmp.RkhsOptions2D(support_points=50))
    assert isinstance(result, sfgmp.RkhsResult2D)
    assert result.support_times.shape == (50,) and result.coefficients.shape == (50, 2)
    np.testing.assert_allclose(result.path[0], fixture_world.start, atol=1e-9)
    np.testing.assert_allclose(result.path[-1], fixture_world.goal, atol=1e-9)
    # Deterministic.
    again = sfgmp.RkhsPlanner2D(field, sfgmp.RkhsOptions2D(support_points=50)).solve(
        fixture_world.start, fixture_world.goal)
    np.testing.assert_array_equal(result.path, again.path)


def test_random_world_and_training_data():
    options = sfgmp.WorldOptions2D(seed=3, discs=4, boxes=2)
    a, b = sfgmp.random_world(options), sfgmp.random_world(options)
    assert a == b and a.obstacles == 6
    assert a.signed_distance(a.start) >= options.endpoint_clearance
    data = sfgmp.sample_training_data(a, sfgmp.WorldSamplingOptions(seed=1))
    d = a.signed_distance(data.points)
    occupied = data.labels == 1
    np.testing.assert_allclose(d[occupied], 0.0, atol=1e-9)
    assert np.all(d[~occupied] > 0.05 - 1e-12)
    d, g = a.signed_distance_and_gradient(np.array([[5.0, 5.0]]))
    assert g.shape == (1, 2)


def test_plan_selects_the_planner_by_name(two_disc_map, two_disc_world):
    names = sfgmp.planner_names()
    assert names[:2] == ["sfgmp", "rkhs"]
    assert ("rrtstar" in names) == sfgmp.HAVE_OMPL
    s, g = two_disc_world.start, two_disc_world.goal
    rkhs = sfgmp.plan(two_disc_map, s, g, sfgmp.RkhsOptions2D(max_iterations=20))
    assert isinstance(rkhs, sfgmp.RkhsResult2D)  # chosen by the options' type
    sf = sfgmp.plan(two_disc_map, s, g, planner="SFGMP")  # names are case-insensitive
    assert isinstance(sf, sfgmp.SfgmpResult2D)
    with pytest.raises(ValueError, match=r"unknown planner 'astar' \(expected sfgmp, rkhs"):
        sfgmp.plan(two_disc_map, s, g, planner="astar")
    with pytest.raises(ValueError, match="select no planner"):
        sfgmp.plan(two_disc_map, s, g, sfgmp.PathMetricsOptions())
    with pytest.raises(ValueError, match="takes none"):
        sfgmp.plan(two_disc_map, s, g, planner="rkhs", initial=[s, g])
    if not sfgmp.HAVE_OMPL:
        with pytest.raises(ValueError, match="needs the OMPL plugin"):
            sfgmp.plan(two_disc_map, s, g, planner="rrtstar")


@pytest.mark.skipif(not sfgmp.HAVE_OMPL, reason="built without the OMPL plugin")
def test_ompl_baselines(two_disc_map, two_disc_world):
    options = sfgmp.OmplOptions2D(time_budget=2.0, seed=5)
    planner = sfgmp.OmplPlanner2D(two_disc_map, "rrtconnect", options)
    result = planner.solve(two_disc_world.start, two_disc_world.goal)
    assert result.status == sfgmp.PlannerStatus.exact_solution
    assert np.all(planner.is_valid(result.path))
    np.testing.assert_allclose(result.path[0], two_disc_world.start, atol=1e-9)
    again = planner.solve(two_disc_world.start, two_disc_world.goal)
    np.testing.assert_array_equal(result.path, again.path)  # ends at the first solution
    coarse = sfgmp.coarse_path(two_disc_map, two_disc_world.start, two_disc_world.goal)
    refined = sfgmp.plan(two_disc_map, two_disc_world.start, two_disc_world.goal,
                         sfgmp.SfgmpOptions2D(seed=1), initial=coarse.path)
    assert refined.success
    star = sfgmp.plan(two_disc_map, two_disc_world.start, two_disc_world.goal,
                      sfgmp.OmplOptions2D(time_budget=0.3, seed=2), planner="rrtstar")
    assert star.success


@pytest.mark.skipif(not sfgmp.HAVE_OMPL, reason="built without the OMPL plugin")
def test_comparison_end_to_end(two_disc_map, two_disc_world, tmp_path):
    import json

    pairs = np.array([np.r_[two_disc_world.start, two_disc_world.goal],
                      [1.0, 9.0, 9.0, 1.0]])
    path = tmp_path / "pairs.csv"
    sfgmp.write_pairs(pairs, path)
    np.testing.assert_array_equal(sfgmp.read_pairs(path), pairs)
    options = sfgmp.ComparisonOptions2D(planners=["sfgmp", "rrtconnect"], repetitions=2,
                                        budget=0.2, seed=3)
    options.sfgmp.max_iterations = 100
    seen = []
    comparison = sfgmp.run_comparison(two_disc_map, pairs, options,
                                      progress=lambda f, msg: seen.append(f))
    assert seen and seen[-1] == pytest.approx(1.0)
    assert comparison.planners == ["sfgmp", "rrtconnect"]
    assert len(comparison.pairs) == 2 and len(comparison.pairs[0].runs["sfgmp"]) == 2
    report = json.loads(comparison.to_json())
    assert set(report) == {"pairs", "summary"}
    assert set(report["summary"]["sfgmp"]) >= {"success_rate", "max_occupancy_mean",
                                                "max_occupancy_std", "length_mean",
                                                "length_std", "time_mean"}
    assert comparison.summary["sfgmp"].success_rate == report["summary"]["sfgmp"]["success_rate"]
    assert "|" in comparison.to_markdown()
    files = comparison.write_figure_data(two_disc_map, tmp_path / "fig",
                                         sfgmp.FigureOptions(pixel_size=0.1, all_pairs=False))
    assert sorted(os.path.basename(f) for f in files) == ["figures.json", "map.png"]
    data = json.loads((tmp_path / "fig" / "figures.json").read_text())
    assert [p["index"] for p in data["pairs"]] == [0]  # all_pairs=False: the first pair only
    runs = comparison.pairs[0].runs["sfgmp"]
    np.testing.assert_array_equal(data["pairs"][0]["planners"]["sfgmp"]["paths"][0], runs[0].path)


def test_simulation_study_smoke(tmp_path):
    import json

    options = sfgmp.SimulationOptions(seeds=2, rkhs_support=[5, 50])
    assert options.world == sfgmp.SimulationOptions.default_world()
    seen = []
    report = sfgmp.run_simulation_study(options, progress=lambda f, msg: seen.append(f))
    again = sfgmp.run_simulation_study(options)
    assert seen and seen[-1] == pytest.approx(1.0)
    assert isinstance(report.map, sfgmp.HilbertMap2D) and 0.9 < report.map_agreement <= 1.0
    assert report.rkhs_cost.field == "cost_field" and report.rkhs_cost.planner == "rkhs"
    assert [r.support for r in report.rkhs_map] == [5, 50]
    assert [r.seed for r in report.sfgmp] == [0, 1]
    assert report.sfgmp_successes == sum(r.success for r in report.sfgmp)
    assert report.sfgmp_mean_path.shape == (options.mean_path_samples, 2)
    for a, b in zip(report.sfgmp, again.sfgmp):  # deterministic
        np.testing.assert_array_equal(a.result.path, b.result.path)
    # The reported on-map figures are evaluate_path's on the report's own map and world.
    run = report.sfgmp[0]
    metrics = sfgmp.evaluate_path(report.map, run.result.path, report.world.start,
                                  report.world.goal, signed_distance=report.world)
    assert metrics.max_occupancy == pytest.approx(run.on_map.max_occupancy, abs=1e-12)
    assert metrics.min_clearance == pytest.approx(run.on_map.min_clearance, abs=1e-12)
    # The report of `sfgmp simulate --out`, made from Python.
    assert report.options == options
    assert report.rkhs_map_successes == sum(r.success for r in report.rkhs_map)
    j = json.loads(report.to_json())
    assert j["sfgmp_successes"] == report.sfgmp_successes
    assert j["rkhs_hilbert_map_successes"] == report.rkhs_map_successes
    assert [r["support"] for r in j["rkhs_hilbert_map"]] == [5, 50]
    assert j["sfgmp"][0]["on_hilbert_map"]["max_occupancy"] == run.on_map.max_occupancy
    table = report.to_markdown()
    assert table.startswith("# Simulation study") and table.count("(Fig. 4) |") == 2
    files = report.write_images(tmp_path / "figures")
    assert sorted(os.path.basename(f) for f in files) == ["cost_field.png", "hilbert_map.png"]
    assert j["images"]["hilbert_map"] == "hilbert_map.png"
    np.testing.assert_array_equal(j["sfgmp"][0]["path"], run.result.path)
    assert j["sfgmp"][0]["trace"]["max_occupancy"] == [r.max_occupancy for r in run.result.trace]


def test_default_plan_goes_round_an_obstacle_crossed_through_its_centre(
        centre_blocked_map, centre_blocked_world):
    w = centre_blocked_world
    # SFGMP from the straight line stays stuck on the disc ...
    line = sfgmp.plan(centre_blocked_map, w.start, w.goal, sfgmp.SfgmpOptions2D(init="straight"))
    assert not line.success
    assert str(line.init.used) == "straight"
    # ... the default call starts from the global stage's corridor and succeeds.
    result = sfgmp.plan(centre_blocked_map, w.start, w.goal)
    assert result.status == sfgmp.PlannerStatus.exact_solution
    assert str(result.init.requested) == "auto"
    assert str(result.init.used) == "global"
    assert result.init.start_max_occupancy < 0.5
    assert result.metrics.max_occupancy < 0.5
    clearance = w.signed_distance(result.path)
    assert np.all(clearance > 0)
    # A query on the same map reuses its lattice.
    again = sfgmp.plan(centre_blocked_map, w.start, w.goal, sfgmp.SfgmpOptions2D(seed=1))
    assert again.init.build_seconds == 0.0


def test_global_planner_and_replan(centre_blocked_map, centre_blocked_world):
    w = centre_blocked_world
    options = sfgmp.GlobalPlannerOptions(corridors=2, corridor_slack=0.5)
    planner = sfgmp.GlobalPlanner2D(options)
    plan = planner.plan(centre_blocked_map, w.start, w.goal)
    assert plan.status == sfgmp.PlannerStatus.exact_solution
    assert len(plan.corridors) == 2  # above and below the disc
    words = {tuple(c.word) for c in plan.corridors}
    assert len(words) == 2
    for c in plan.corridors:
        assert c.path.shape[1] == 2
        assert planner.homotopy_word(c.path) == c.word
    assert planner.info.nodes > 0 and planner.info.bytes > 0
    with pytest.raises(ValueError, match="validThreshold"):
        sfgmp.GlobalPlanner2D(sfgmp.GlobalPlannerOptions(valid_threshold=2.0))
    # Warm start: continue from a third of the way.
    sp = sfgmp.SfgmpPlanner2D(centre_blocked_map)
    first = sp.solve(w.start, w.goal)
    here = first.path[len(first.path) // 3]
    again = sp.replan(first, here, w.goal)
    assert again.success
    assert str(again.init.used) == "warm"
    np.testing.assert_allclose(again.path[0], here, atol=1e-6)
