"""Options by keyword on every call and planner constructor that takes an options struct.

Oracle: the same call with the options object built by hand gives the same result (paths,
points, obstacles bit for bit); keywords set over a given object; a name that is no field
raises TypeError naming the call, the keyword, the closest field and every valid one.
"""

import inspect
import re

import numpy as np
import pytest

import sfgmp

needs_ompl = pytest.mark.skipif(not sfgmp.HAVE_OMPL, reason="built without the OMPL plugin")


def field_names(cls):
    return [f[0] for f in cls.FIELDS]


def assert_names_mistake(call, owner, wrong, closest, cls):
    with pytest.raises(TypeError) as info:
        call()
    message = str(info.value)
    assert message.startswith(owner), message
    assert f"unexpected keyword argument '{wrong}'" in message, message
    assert f"did you mean '{closest}'" in message, message
    valid = message.split("valid keywords: ", 1)[1]
    assert valid.split(", ") == field_names(cls), message


def test_random_world_and_its_training_data(fixture_world):
    a = sfgmp.random_world(seed=3, discs=5)
    b = sfgmp.random_world(sfgmp.WorldOptions2D(seed=3, discs=5))
    c = sfgmp.random_world(sfgmp.WorldOptions2D(discs=5), seed=3)  # keywords over the object
    grid = np.random.default_rng(0).uniform(0.0, 10.0, (200, 2))
    for w in (b, c):
        np.testing.assert_array_equal(w.start, a.start)
        np.testing.assert_array_equal(w.signed_distance(grid), a.signed_distance(grid))
        assert w.obstacles == a.obstacles
    w3 = sfgmp.random_world(dimension=3, seed=1)
    assert isinstance(w3, sfgmp.World3D)
    assert isinstance(sfgmp.random_world(), sfgmp.World2D)
    assert_names_mistake(lambda: sfgmp.random_world(sed=1), "random_world()", "sed", "seed",
                         sfgmp.WorldOptions2D)
    with pytest.raises(TypeError, match="WorldOptions3D for dimension 3"):
        sfgmp.random_world(sfgmp.WorldOptions2D(), dimension=3)

    d1 = sfgmp.sample_training_data(a, seed=2)
    d2 = sfgmp.sample_training_data(a, sfgmp.WorldSamplingOptions(seed=2))
    np.testing.assert_array_equal(d1.points, d2.points)
    assert_names_mistake(lambda: sfgmp.sample_training_data(a, seeds=2),
                         "sample_training_data()", "seeds", "seed", sfgmp.WorldSamplingOptions)


def scans():
    angles = np.linspace(-np.pi / 2, np.pi / 2, 31)
    return [sfgmp.LaserScan(x=0.1 * i, y=0.0, theta=0.0, angles=angles,
                            ranges=np.full(31, 3.0), max_range=10.0) for i in range(3)]


def test_scans_to_points_and_carmen_to_dataset(tmp_path):
    s = scans()
    a = sfgmp.scans_to_points(s, seed=4, free_per_metre=1.0)
    b = sfgmp.scans_to_points(s, sfgmp.ScanSamplingOptions(seed=4, free_per_metre=1.0))
    np.testing.assert_array_equal(a.points, b.points)
    assert_names_mistake(lambda: sfgmp.scans_to_points(s, free_per_meter=1.0),
                         "scans_to_points()", "free_per_meter", "free_per_metre",
                         sfgmp.ScanSamplingOptions)

    log_file = tmp_path / "three.log"
    beams = " ".join(["3.0"] * 180)
    log_file.write_text("".join(f"FLASER 180 {beams} {0.1 * i} 0 0 {0.1 * i} 0 0 {i}.0 host {i}.0\n"
                                for i in range(3)))
    log = sfgmp.read_carmen_log(log_file, max_range=40.0)
    assert log.scans[0].max_range == 40.0
    assert sfgmp.read_carmen_log(log_file, options=sfgmp.CarmenOptions(max_range=40.0)) \
        .scans[0].max_range == 40.0
    c = log.to_dataset(seed=1)
    d = log.to_dataset(sfgmp.ScanSamplingOptions(seed=1))
    np.testing.assert_array_equal(c.points, d.points)
    assert_names_mistake(lambda: log.to_dataset(sead=1), "CarmenLog.to_dataset()", "sead",
                         "seed", sfgmp.ScanSamplingOptions)
    assert_names_mistake(lambda: sfgmp.read_carmen_log(log_file, max_rang=1.0),
                         "read_carmen_log()", "max_rang", "max_range", sfgmp.CarmenOptions)


def test_planner_constructors(ring_map):
    start, goal = [1.0, 1.0], [5.0, 5.0]
    a = sfgmp.SfgmpPlanner2D(ring_map, seed=1, max_iterations=20)
    b = sfgmp.SfgmpPlanner2D(ring_map, sfgmp.SfgmpOptions2D(seed=1, max_iterations=20))
    c = sfgmp.SfgmpPlanner2D(field=ring_map, options=sfgmp.SfgmpOptions2D(seed=1),
                             max_iterations=20)
    assert a.options == b.options == c.options
    np.testing.assert_array_equal(a.solve(start, goal).path, b.solve(start, goal).path)
    assert sfgmp.SfgmpPlanner2D(ring_map).options == sfgmp.SfgmpOptions2D()
    assert_names_mistake(lambda: sfgmp.SfgmpPlanner2D(ring_map, max_iteration=3),
                         "SfgmpPlanner2D()", "max_iteration", "max_iterations",
                         sfgmp.SfgmpOptions2D)

    r = sfgmp.RkhsPlanner2D(ring_map, step_size=0.05, max_iterations=10)
    assert r.options == sfgmp.RkhsOptions2D(step_size=0.05, max_iterations=10)
    assert_names_mistake(lambda: sfgmp.RkhsPlanner2D(ring_map, step_sise=0.1), "RkhsPlanner2D()",
                         "step_sise", "step_size", sfgmp.RkhsOptions2D)

    g = sfgmp.GlobalPlanner2D(corridors=2)
    assert g.options == sfgmp.GlobalPlannerOptions(corridors=2)
    g_body = sfgmp.GlobalPlanner2D(body_points=[[0.0, 0.0], [0.1, 0.0]], corridors=2)
    assert g_body.options.corridors == 2
    assert_names_mistake(lambda: sfgmp.GlobalPlanner2D(coridors=2), "GlobalPlanner2D()",
                         "coridors", "corridors", sfgmp.GlobalPlannerOptions)

    s3 = sfgmp.SfgmpPlanner3D
    assert "fields" in inspect.signature(s3.__init__).parameters
    doc = sfgmp.SfgmpPlanner2D.__init__.__doc__
    assert "``max_iterations``" in doc and "``seed``" in doc


@needs_ompl
def test_ompl_planner_and_coarse_path(ring_map):
    start, goal = [1.0, 1.0], [5.0, 5.0]
    p = sfgmp.OmplPlanner2D(ring_map, "rrtconnect", seed=5, time_budget=0.5)
    assert p.options == sfgmp.OmplOptions2D(seed=5, time_budget=0.5)
    assert_names_mistake(lambda: sfgmp.OmplPlanner2D(ring_map, "rrtstar", time_budjet=1.0),
                         "OmplPlanner2D()", "time_budjet", "time_budget", sfgmp.OmplOptions2D)
    a = sfgmp.coarse_path(ring_map, start, goal, seed=2)
    b = sfgmp.coarse_path(ring_map, start, goal, sfgmp.CoarsePathOptions2D(seed=2))
    np.testing.assert_array_equal(a.path, b.path)
    assert_names_mistake(lambda: sfgmp.coarse_path(ring_map, start, goal, sede=2),
                         "coarse_path()", "sede", "seed", sfgmp.CoarsePathOptions2D)


def test_every_keyword_call_documents_its_fields():
    calls = [(sfgmp.random_world, sfgmp.WorldOptions2D),
             (sfgmp.sample_training_data, sfgmp.WorldSamplingOptions),
             (sfgmp.scans_to_points, sfgmp.ScanSamplingOptions),
             (sfgmp.read_carmen_log, sfgmp.CarmenOptions),
             (sfgmp.CarmenLog.to_dataset, sfgmp.ScanSamplingOptions),
             (sfgmp.RkhsPlanner3D.__init__, sfgmp.RkhsOptions3D),
             (sfgmp.fit_map, sfgmp.HilbertMapOptions),
             (sfgmp.render_occupancy, sfgmp.RenderOptions),
             (sfgmp.run_simulation_study, sfgmp.SimulationOptions)]
    if sfgmp.HAVE_OMPL:
        calls.append((sfgmp.coarse_path, sfgmp.CoarsePathOptions2D))
        calls.append((sfgmp.run_comparison, sfgmp.ComparisonOptions2D))
        calls.append((sfgmp.Comparison2D.write_figure_data, sfgmp.FigureOptions))
    if sfgmp.HAVE_OCTOMAP:
        calls.append((sfgmp.octomap_to_points, sfgmp.OctomapImportOptions))
        calls.append((sfgmp.scan_graph_to_points, sfgmp.ScanGraphImportOptions))
    for call, cls in calls:
        doc = inspect.getdoc(call)
        assert "**fields" in doc, call
        if call is not sfgmp.fit_map:
            for name in field_names(cls):
                assert re.search(rf"``{name}``", doc), (call, name)


def test_the_options_classes_name_every_valid_keyword():
    with pytest.raises(TypeError, match=r"'gama' \(did you mean 'gamma'\?\); valid keywords: "
                                        r"features, "):
        sfgmp.HilbertMapOptions(gama=1.0)
    assert_names_mistake(lambda: sfgmp.fit_map(np.zeros((2, 2)), [0, 1], gama=1.0), "fit_map()",
                         "gama", "gamma", sfgmp.HilbertMapOptions)


def test_render_occupancy_by_keyword(ring_map):
    window = ((0.0, 0.0), (6.0, 6.0))
    a = sfgmp.render_occupancy(ring_map, window, pixel_size=0.1)
    b = sfgmp.render_occupancy(ring_map, window, sfgmp.RenderOptions(pixel_size=0.1))
    np.testing.assert_array_equal(a.image, b.image)
    assert a.image.shape[:2] == (60, 60)
    assert_names_mistake(lambda: sfgmp.render_occupancy(ring_map, window, pixel_sise=0.1),
                         "render_occupancy()", "pixel_sise", "pixel_size", sfgmp.RenderOptions)


@needs_ompl
def test_run_comparison_and_its_figure_data_by_keyword(ring_map, tmp_path):
    pairs = np.array([[1.0, 1.0, 5.0, 5.0]])
    a = sfgmp.run_comparison(ring_map, pairs, planners=["sfgmp"], repetitions=1, seed=3)
    b = sfgmp.run_comparison(ring_map, pairs, sfgmp.ComparisonOptions2D(
        planners=["sfgmp"], repetitions=1, seed=3))
    np.testing.assert_array_equal(a.pairs[0].runs["sfgmp"][0].path,
                                  b.pairs[0].runs["sfgmp"][0].path)
    assert_names_mistake(lambda: sfgmp.run_comparison(ring_map, pairs, repetition=1),
                         "run_comparison()", "repetition", "repetitions",
                         sfgmp.ComparisonOptions2D)
    files = a.write_figure_data(ring_map, tmp_path / "fig", pixel_size=0.1)
    assert sorted(f.rsplit("/", 1)[-1] for f in files) == ["figures.json", "map.png"]
    assert_names_mistake(lambda: a.write_figure_data(ring_map, tmp_path / "x", pixel_sise=0.1),
                         "Comparison2D.write_figure_data()", "pixel_sise", "pixel_size",
                         sfgmp.FigureOptions)


def test_run_simulation_study_names_a_mistake():
    assert_names_mistake(lambda: sfgmp.run_simulation_study(seed=2), "run_simulation_study()",
                         "seed", "seeds", sfgmp.SimulationOptions)


def test_cost_fields_gp_paths_and_metrics_by_keyword(ring_map, fixture_world):
    a = sfgmp.DistanceCostField2D(fixture_world, epsilon=0.3)
    assert a.options == sfgmp.CostFieldOptions(epsilon=0.3)
    assert_names_mistake(lambda: sfgmp.DistanceCostField2D(fixture_world, epsilom=0.3),
                         "DistanceCostField2D()", "epsilom", "epsilon", sfgmp.CostFieldOptions)
    p1 = sfgmp.GPPath2D([0.0, 0.0], [4.0, 1.0], max_terms=50)
    p2 = sfgmp.GPPath2D([0.0, 0.0], [4.0, 1.0], sfgmp.GPPathOptions2D(max_terms=50))
    t = np.linspace(0.0, 1.0, 11)
    np.testing.assert_array_equal(p1(t), p2(t))
    polyline = np.array([[0.0, 0.0], [2.0, 1.5], [4.0, 1.0]])
    q1 = sfgmp.GPPath2D.from_polyline(polyline, max_terms=50, noise=1e-3)
    q2 = sfgmp.GPPath2D.from_polyline(polyline, sfgmp.GPPathOptions2D(max_terms=50), 1e-3)
    np.testing.assert_array_equal(q1(t), q2(t))
    assert_names_mistake(lambda: sfgmp.GPPath2D.from_polyline(polyline, max_term=5),
                         "GPPath2D.from_polyline()", "max_term", "max_terms",
                         sfgmp.GPPathOptions2D)
    path = np.array([[1.0, 1.0], [5.0, 1.0]])
    m1 = sfgmp.evaluate_path(ring_map, path, spacing=0.05)
    m2 = sfgmp.evaluate_path(ring_map, path, options=sfgmp.PathMetricsOptions(spacing=0.05))
    for key, value in m1.to_dict().items():  # min_clearance is NaN without a geometry
        np.testing.assert_equal(value, m2.to_dict()[key])
    assert m1.samples == m2.samples and m1.samples >= 4.0 / 0.05
    assert_names_mistake(lambda: sfgmp.evaluate_path(ring_map, path, spaceing=0.05),
                         "evaluate_path()", "spaceing", "spacing", sfgmp.PathMetricsOptions)


@needs_ompl
def test_set_coarse_planner_by_keyword(ring_map):
    p = sfgmp.SfgmpPlanner2D(ring_map, init="coarse", max_iterations=5, seed=1)
    p.set_coarse_planner(seed=4)
    assert p.solve([1.0, 1.0], [5.0, 5.0]).init.used == sfgmp.Initialisation.coarse
    assert_names_mistake(lambda: p.set_coarse_planner(sede=4),
                         "SfgmpPlanner2D.set_coarse_planner()", "sede", "seed",
                         sfgmp.CoarsePathOptions2D)
