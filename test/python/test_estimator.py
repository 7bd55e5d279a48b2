"""HilbertMap2D / 3D as scikit-learn estimators, checked with scikit-learn itself.

Oracles: the factory HilbertMap2D.fit_new on the same options (bit-identical weights: same seed,
same data), the logistic function sigma(z) = 1 / (1 + e^-z) between decision_function and
predict_proba, accuracy counted by hand, and scikit-learn's own fold splitting.
"""

import copy
import pickle

import numpy as np
import pytest

import sfgmp

sklearn = pytest.importorskip("sklearn")
from sklearn.base import clone, is_classifier  # noqa: E402
from sklearn.exceptions import NotFittedError as SklearnNotFitted  # noqa: E402
from sklearn.model_selection import GridSearchCV, StratifiedKFold, cross_val_score  # noqa: E402
from sklearn.pipeline import Pipeline  # noqa: E402
from sklearn.preprocessing import FunctionTransformer  # noqa: E402
from sklearn.utils.validation import check_is_fitted  # noqa: E402

PARAMS = dict(gamma=20.0, spacing=0.2, seed=3)


def test_constructor_takes_options_as_keywords(ring):
    m = sfgmp.HilbertMap2D(**PARAMS)
    params = m.get_params()
    assert set(params) == {f[0] for f in sfgmp.HilbertMapOptions.FIELDS}
    assert params["gamma"] == 20.0 and params["features"] == "sparse"
    assert params["epochs"] == sfgmp.HilbertMapOptions().epochs  # the C++ default
    assert repr(m) == "HilbertMap2D(gamma=20.0, spacing=0.2, seed=3)"
    assert not m.fitted and is_classifier(m)
    with pytest.raises(TypeError, match=r"unknown parameter 'gama' \(did you mean 'gamma'\?\)"):
        sfgmp.HilbertMap2D(gama=1.0)
    with pytest.raises(ValueError, match="gamma"):
        sfgmp.HilbertMap2D(gamma=-1.0)  # out of range: named at once


def test_unfitted_map_refuses_every_query(ring):
    points, labels, _ = ring
    m = sfgmp.HilbertMap2D(**PARAMS)
    for call in (lambda: m.predict_proba(points), lambda: m.predict(points),
                 lambda: m.decision_function(points), lambda: m.occupancy(points),
                 lambda: m.bounds, lambda: m.features, lambda: m.save("never.hmap"),
                 lambda: sfgmp.plan(m, [1.0, 1.0], [5.0, 5.0])):
        with pytest.raises(sfgmp.NotFittedError, match="not fitted yet"):
            call()
    assert issubclass(sfgmp.NotFittedError, ValueError)
    assert issubclass(sfgmp.NotFittedError, AttributeError)
    with pytest.raises(SklearnNotFitted):
        check_is_fitted(m)
    copy.deepcopy(m)  # an unfitted estimator still copies


def test_fit_trains_in_place_like_the_factory(ring):
    points, labels, _ = ring
    m = sfgmp.HilbertMap2D(**PARAMS)
    assert m.fit(points, labels) is m
    check_is_fitted(m)
    reference = sfgmp.HilbertMap2D.fit_new(points, labels, sfgmp.HilbertMapOptions(**PARAMS))
    np.testing.assert_array_equal(m.weights, reference.weights)
    assert m.steps == reference.steps > 0
    assert m.bounds.lo.tolist() == reference.bounds.lo.tolist()
    np.testing.assert_array_equal(m.classes_, [0, 1])
    assert m.n_features_in_ == 2
    # Fitting again starts over (scikit-learn's fit), it does not continue.
    m.fit(points, labels)
    np.testing.assert_array_equal(m.weights, reference.weights)
    # A dataset works as X.
    data = sfgmp.Dataset2D(points, labels)
    np.testing.assert_array_equal(sfgmp.HilbertMap2D(**PARAMS).fit(data).weights,
                                  reference.weights)
    # -1 / 1 labels: the same map, predict answers in the caller's coding.
    pm = sfgmp.HilbertMap2D(**PARAMS).fit(points, np.where(labels > 0, 1, -1))
    np.testing.assert_array_equal(pm.classes_, [-1, 1])
    assert set(np.unique(pm.predict(points))) <= {-1, 1}


def test_predictions_agree_with_the_map(ring, ring_map):
    points, labels, _ = ring
    m = sfgmp.HilbertMap2D(**PARAMS).fit(points, labels)
    x = np.random.default_rng(1).uniform(0.0, 6.0, (300, 2))
    proba = m.predict_proba(x)
    assert proba.shape == (300, 2)
    np.testing.assert_allclose(proba.sum(axis=1), 1.0, atol=1e-15)
    np.testing.assert_array_equal(proba[:, 1], m.occupancy(x))
    z = m.decision_function(x)
    np.testing.assert_allclose(1.0 / (1.0 + np.exp(-z)), proba[:, 1], rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(m.predict(x), (proba[:, 1] > 0.5).astype(int))
    accuracy = np.mean(m.predict(points) == labels)
    assert m.score(points, labels) == pytest.approx(accuracy, abs=1e-15)
    assert accuracy > 0.9
    with pytest.raises(ValueError, match="2-D array"):
        m.predict(x[0])


def test_get_and_set_params():
    m = sfgmp.HilbertMap2D(**PARAMS)
    assert m.set_params(gamma=5.0, features="fourier") is m
    assert m.get_params()["gamma"] == 5.0 and m.get_params()["features"] == "fourier"
    assert m.options_from_params() == sfgmp.HilbertMapOptions(
        gamma=5.0, spacing=0.2, seed=3, features="fourier")
    with pytest.raises(ValueError, match=r"'spacng' \(did you mean 'spacing'\?\)"):
        m.set_params(spacng=0.1)
    with pytest.raises(ValueError, match="spacing"):
        m.set_params(spacing=0.0)
    assert m.get_params()["spacing"] == 0.2  # a refused set_params changes nothing


def test_clone_and_copy(ring):
    points, labels, _ = ring
    m = sfgmp.HilbertMap2D(**PARAMS).fit(points, labels)
    c = clone(m)
    assert not c.fitted and c.get_params() == m.get_params()
    np.testing.assert_array_equal(c.fit(points, labels).weights, m.weights)
    # A map made in C++ (the factory, a file) has the parameters of its options.
    made = sfgmp.fit_map(points, labels, **PARAMS)
    assert clone(made).get_params() == m.get_params()
    d = copy.deepcopy(m)
    np.testing.assert_array_equal(d.weights, m.weights)
    np.testing.assert_array_equal(d.classes_, m.classes_)
    assert d.get_params() == m.get_params()


def test_cross_val_score_matches_manual_folds(ring):
    points, labels, _ = ring
    scores = cross_val_score(sfgmp.HilbertMap2D(**PARAMS), points, labels, cv=3)
    manual = []
    for train, test in StratifiedKFold(n_splits=3).split(points, labels):
        fold = sfgmp.HilbertMap2D.fit_new(points[train], labels[train],
                                          sfgmp.HilbertMapOptions(**PARAMS))
        manual.append(np.mean((fold.occupancy(points[test]) > 0.5) == (labels[test] == 1)))
    np.testing.assert_allclose(scores, manual, rtol=0, atol=1e-15)
    assert np.all(scores > 0.8)


def test_grid_search_picks_the_best_mean_score(ring):
    points, labels, _ = ring
    grid = {"gamma": [2.0, 20.0], "spacing": [0.2]}
    search = GridSearchCV(sfgmp.HilbertMap2D(seed=3), grid, cv=3).fit(points, labels)
    means = [cross_val_score(sfgmp.HilbertMap2D(seed=3, spacing=0.2, gamma=g), points, labels,
                             cv=3).mean() for g in grid["gamma"]]
    assert search.best_params_["gamma"] == grid["gamma"][int(np.argmax(means))]
    assert search.best_score_ == pytest.approx(max(means), abs=1e-15)
    assert isinstance(search.best_estimator_, sfgmp.HilbertMap2D)
    assert search.best_estimator_.fitted


def test_pipeline(ring):
    points, labels, _ = ring
    shift = np.array([10.0, -4.0])
    pipe = Pipeline([("shift", FunctionTransformer(lambda x: x + shift)),
                     ("map", sfgmp.HilbertMap2D(**PARAMS))]).fit(points, labels)
    direct = sfgmp.HilbertMap2D(**PARAMS).fit(points + shift, labels)
    np.testing.assert_array_equal(pipe.predict_proba(points), direct.predict_proba(points + shift))
    assert pipe.score(points, labels) == direct.score(points + shift, labels)


def test_partial_fit_starts_from_the_first_batch(ring):
    points, labels, _ = ring
    order = np.random.default_rng(0).permutation(len(points))
    m = sfgmp.HilbertMap2D(**PARAMS, margin=0.5)
    chunks = np.array_split(order, 8)
    assert m.partial_fit(points[chunks[0]], labels[chunks[0]], classes=[0, 1]) is m
    first = points[chunks[0]]
    np.testing.assert_allclose(m.bounds.lo, first.min(axis=0) - 0.5)
    np.testing.assert_allclose(m.bounds.hi, first.max(axis=0) + 0.5)
    before = m.objective(points, labels)
    for chunk in chunks[1:]:
        m.partial_fit(points[chunk], labels[chunk])
    assert m.objective(points, labels) < before
    assert m.steps == len(points)


def test_3d_estimator():
    rng = np.random.default_rng(2)
    x = rng.uniform(-1.0, 1.0, (500, 3))
    y = (np.linalg.norm(x, axis=1) < 0.6).astype(int)
    m = sfgmp.HilbertMap3D(gamma=4.0, spacing=0.25, margin=0.3).fit(x, y)
    assert m.predict_proba(x).shape == (500, 3 - 1)
    assert m.score(x, y) > 0.8


def test_keyword_options_on_the_helpers(ring):
    points, labels, _ = ring
    a = sfgmp.fit_map(points, labels, gamma=20.0, spacing=0.2)
    b = sfgmp.fit_map(points, labels, options=sfgmp.HilbertMapOptions(gamma=20.0, spacing=0.2))
    np.testing.assert_array_equal(a.weights, b.weights)
    c = sfgmp.fit_map(points, labels, sfgmp.HilbertMapOptions(gamma=20.0), spacing=0.2)
    np.testing.assert_array_equal(a.weights, c.weights)  # keywords over the object
    with pytest.raises(TypeError, match="did you mean 'gamma'"):
        sfgmp.fit_map(points, labels, gama=20.0)
    r1 = sfgmp.plan(a, [1.0, 1.0], [5.0, 5.0], seed=1, max_iterations=20)
    r2 = sfgmp.plan(a, [1.0, 1.0], [5.0, 5.0], sfgmp.SfgmpOptions2D(seed=1, max_iterations=20))
    np.testing.assert_array_equal(r1.path, r2.path)


def test_dataset_bounds_is_a_property_like_the_maps(ring):
    points, labels, _ = ring
    data = sfgmp.Dataset2D(points, labels)
    np.testing.assert_array_equal(data.bounds.lo, points.min(axis=0))
    m = sfgmp.fit_map(data, margin=0.0, gamma=20.0, spacing=0.2)
    np.testing.assert_allclose(m.bounds.lo, data.bounds.lo)


@pytest.mark.parametrize("protocol", [2, pickle.HIGHEST_PROTOCOL])
def test_pickle_round_trip_unfitted_and_fitted(ring, protocol):
    points, labels, _ = ring
    unfitted = sfgmp.HilbertMap2D(**PARAMS)
    back = pickle.loads(pickle.dumps(unfitted, protocol))
    assert type(back) is sfgmp.HilbertMap2D and not back.fitted
    assert back.get_params() == unfitted.get_params()
    assert repr(back) == repr(unfitted)

    fitted = sfgmp.HilbertMap2D(**PARAMS).fit(points, labels)
    back = pickle.loads(pickle.dumps(fitted, protocol))
    assert back.fitted and back.get_params() == fitted.get_params()
    np.testing.assert_array_equal(back.predict_proba(points), fitted.predict_proba(points))
    np.testing.assert_array_equal(back.weights, fitted.weights)
    np.testing.assert_array_equal(back.classes_, fitted.classes_)
    assert back.steps == fitted.steps and back.n_features_in_ == 2
    assert back.bounds.lo.tolist() == fitted.bounds.lo.tolist()
    # Training continues the same after the round trip (same step count, same state).
    fitted.partial_fit(points[:200], labels[:200])
    back.partial_fit(points[:200], labels[:200])
    np.testing.assert_array_equal(back.weights, fitted.weights)


def test_pickle_of_factory_maps_and_3d():
    rng = np.random.default_rng(4)
    x = rng.uniform(-1.0, 1.0, (400, 3))
    y = (np.linalg.norm(x, axis=1) < 0.6).astype(int)
    m = sfgmp.HilbertMap3D.fit_new(x, y, sfgmp.HilbertMapOptions(gamma=4.0, spacing=0.25))
    back = pickle.loads(pickle.dumps(m))
    assert type(back) is sfgmp.HilbertMap3D
    np.testing.assert_array_equal(back.occupancy(x), m.occupancy(x))
    assert back.get_params() == m.get_params()
    with pytest.raises(sfgmp.FormatError, match="pickled HilbertMap"):
        sfgmp.HilbertMap3D()._load_bytes(b"SFGMPMAP not a map")


def test_cross_val_score_in_worker_processes(ring):
    points, labels, _ = ring
    serial = cross_val_score(sfgmp.HilbertMap2D(**PARAMS), points, labels, cv=3)
    parallel = cross_val_score(sfgmp.HilbertMap2D(**PARAMS), points, labels, cv=3, n_jobs=2)
    np.testing.assert_array_equal(parallel, serial)
    fitted = sfgmp.HilbertMap2D(**PARAMS).fit(points, labels)
    assert clone(pickle.loads(pickle.dumps(fitted))).get_params() == fitted.get_params()
