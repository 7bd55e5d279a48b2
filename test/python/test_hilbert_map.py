"""Hilbert maps through the Python API: classification on known geometry, gradients against
finite differences, determinism, streaming, options."""

import copy
import pickle

import numpy as np
import pytest

import sfgmp
from conftest import ring_world


def sigmoid(z):
    return 1.0 / (1.0 + np.exp(-z))


def test_fit_classifies_held_out_points(ring, ring_map):
    _, _, truth = ring
    # Held-out points drawn afresh (another seed): clearly free (>= 0.4 m from any boundary)
    # and clearly occupied (inside the disc, where no training point lies, is unknown: use
    # boundary points instead).
    test_points, test_labels, _ = ring_world(n_wall=400, n_free=800, seed=11)
    p = ring_map.occupancy(test_points)
    assert p.shape == (len(test_points),)
    assert np.all((p >= 0) & (p <= 1))
    auc = sfgmp.roc_auc(p, test_labels)
    acc = sfgmp.accuracy(p, test_labels)
    assert auc > 0.97, auc
    assert acc > 0.9, acc
    # Far from every wall the map is confidently free.
    rng = np.random.default_rng(5)
    far = rng.uniform(0, 6, (2000, 2))
    far = far[truth(far) > 0.6]
    assert np.mean(ring_map.occupancy(far) < 0.5) > 0.97


def test_map_properties(ring_map):
    assert isinstance(ring_map, sfgmp.OccupancyField2D)
    lo, hi = ring_map.bounds
    np.testing.assert_allclose(lo, [-0.5, -0.5], atol=1e-9)
    np.testing.assert_allclose(hi, [6.5, 6.5], atol=1e-9)
    assert ring_map.resolution == pytest.approx(0.2)
    assert isinstance(ring_map.features, sfgmp.SparseFeatures2D)
    assert ring_map.weights.shape == (ring_map.features.size,)
    assert ring_map.options.gamma == 20.0
    assert ring_map.steps > 0
    assert "HilbertMap2D(features=sparse" in repr(ring_map)
    assert sfgmp.HilbertMap2D.dimension == 2


def test_logit_and_occupancy_agree(ring_map):
    x = np.random.default_rng(1).uniform(0, 6, (300, 2))
    np.testing.assert_allclose(ring_map.occupancy(x), sigmoid(ring_map.logit(x)), rtol=1e-12,
                               atol=1e-14)
    # Single points give floats and agree with the batch.
    assert ring_map.occupancy(x[7]) == pytest.approx(ring_map.occupancy(x)[7], abs=1e-15)
    assert isinstance(ring_map.logit(x[7]), float)


@pytest.mark.parametrize("kind", ["sparse", "fourier", "nystrom"])
@pytest.mark.parametrize("dim", [2, 3])
def test_gradient_matches_finite_differences(kind, dim):
    rng = np.random.default_rng(dim)
    n = 600
    points = rng.uniform(-1.0, 1.0, (n, dim))
    labels = (np.linalg.norm(points, axis=1) < 0.6).astype(float)
    options = sfgmp.HilbertMapOptions(features=kind, gamma=4.0, spacing=0.25, components=150,
                                      epochs=2, seed=4, margin=0.3)
    cls = sfgmp.HilbertMap2D if dim == 2 else sfgmp.HilbertMap3D
    hmap = cls.fit_new(points, labels, options)
    assert hmap.features.kind == sfgmp.FeatureKind(kind)
    x = rng.uniform(-0.8, 0.8, (25, dim))
    p, grad = hmap.occupancy_and_gradient(x)
    assert grad.shape == (25, dim)
    np.testing.assert_allclose(p, hmap.occupancy(x), rtol=0, atol=1e-15)
    h = 1e-6
    fd = np.empty_like(grad)
    for k in range(dim):
        e = np.zeros(dim)
        e[k] = h
        fd[:, k] = (hmap.occupancy(x + e) - hmap.occupancy(x - e)) / (2 * h)
    scale = max(1.0, np.abs(grad).max())
    np.testing.assert_allclose(grad, fd, rtol=0, atol=1e-6 * scale)
    # gradient() is the same as the second output.
    np.testing.assert_array_equal(hmap.gradient(x), grad)


def test_fit_is_deterministic_for_a_seed(ring):
    points, labels, _ = ring
    options = sfgmp.HilbertMapOptions(gamma=20.0, spacing=0.3, epochs=2, seed=9)
    a = sfgmp.HilbertMap2D.fit_new(points, labels, options)
    b = sfgmp.HilbertMap2D.fit_new(points, labels, options)
    np.testing.assert_array_equal(a.weights, b.weights)
    c = sfgmp.HilbertMap2D.fit_new(points, labels, options.copy())
    np.testing.assert_array_equal(a.weights, c.weights)
    other = options.copy()
    other.seed = 10
    d = sfgmp.HilbertMap2D.fit_new(points, labels, other)
    assert not np.array_equal(a.weights, d.weights)
    # Random Fourier features depend on the seed too, and are reproducible.
    rff = sfgmp.HilbertMapOptions(features="fourier", components=64, gamma=5.0, seed=2, epochs=1)
    e = sfgmp.HilbertMap2D.fit_new(points, labels, rff)
    f = sfgmp.HilbertMap2D.fit_new(points, labels, rff)
    np.testing.assert_array_equal(e.features.omega, f.features.omega)
    np.testing.assert_array_equal(e.weights, f.weights)


def test_labels_minus_one_and_bool_are_free(ring):
    points, labels, _ = ring
    options = sfgmp.HilbertMapOptions(gamma=20.0, spacing=0.3, epochs=1, seed=1)
    a = sfgmp.HilbertMap2D.fit_new(points, labels, options)
    b = sfgmp.HilbertMap2D.fit_new(points, np.where(labels > 0, 1, -1), options)
    c = sfgmp.HilbertMap2D.fit_new(points, labels.astype(bool), options)
    d = sfgmp.fit_map(sfgmp.Dataset2D(points, labels), options=options)
    for m in (b, c, d):
        np.testing.assert_array_equal(a.weights, m.weights)


def test_partial_fit_streams_scans(ring):
    points, labels, _ = ring
    options = sfgmp.HilbertMapOptions(gamma=20.0, spacing=0.2, seed=0)
    features = sfgmp.SparseFeatures2D(((-0.5, -0.5), (6.5, 6.5)), 0.2, 20.0)
    hmap = sfgmp.HilbertMap2D.on_features(features, ((-0.5, -0.5), (6.5, 6.5)), options)
    assert np.all(hmap.occupancy(points) == 0.5)  # untrained
    order = np.random.default_rng(0).permutation(len(points))
    before = hmap.objective(points, labels)
    for chunk in np.array_split(order, 10):
        hmap.partial_fit(points[chunk], labels[chunk])
    after = hmap.objective(points, labels)
    assert after < before
    assert hmap.steps == len(points)
    assert sfgmp.roc_auc(hmap.occupancy(points), labels) > 0.9
    # train() continues the schedule and lowers the objective further.
    hmap.train(points, labels, epochs=2)
    assert hmap.objective(points, labels) < after
    assert hmap.steps == 3 * len(points)


def test_weights_round_trip_and_copy(ring_map):
    clone = copy.deepcopy(ring_map)
    w = clone.weights
    clone.weights = np.zeros_like(w)
    assert np.all(clone.occupancy(np.array([[1.0, 1.0]])) == 0.5)
    np.testing.assert_array_equal(ring_map.weights, w)  # the original is untouched
    clone.weights = w
    x = np.random.default_rng(3).uniform(0, 6, (50, 2))
    np.testing.assert_array_equal(clone.occupancy(x), ring_map.occupancy(x))
    with pytest.raises(ValueError, match="weights"):
        clone.weights = w[:-1]
    with pytest.raises(ValueError, match="finite"):
        clone.weights = np.full_like(w, np.nan)


def test_options_defaults_repr_and_kwargs():
    # The defaults are checked against the C++ header in test_options.py.
    o = sfgmp.HilbertMapOptions()
    r = repr(o)
    assert r.startswith("HilbertMapOptions(features=") and f"gamma={o.gamma!r}" in r
    o2 = sfgmp.HilbertMapOptions(gamma=80.0, features="fourier", centres="grid")
    assert o2.gamma == 80.0 and o2.features == sfgmp.FeatureKind.fourier
    assert o2 != o and o2.copy() == o2
    assert pickle.loads(pickle.dumps(o2)) == o2
    assert o2.to_dict()["gamma"] == 80.0
    with pytest.raises(TypeError, match="unexpected keyword argument 'gama'"):
        sfgmp.HilbertMapOptions(gama=1.0)
    with pytest.raises(ValueError, match="expected sparse, fourier or nystrom"):
        sfgmp.HilbertMapOptions(features="wavelets")
    bad = sfgmp.HilbertMapOptions(gamma=-1.0)
    with pytest.raises(ValueError, match="gamma"):
        bad.validate()
    with pytest.raises(ValueError, match="gamma"):
        sfgmp.HilbertMap2D.fit_new(np.zeros((3, 2)), np.array([1, 0, 1]), bad)
    assert f"gamma : float, default {o.gamma!r}" in sfgmp.HilbertMapOptions.__doc__


def test_help_is_useful():
    doc = sfgmp.HilbertMap2D.__doc__
    assert "p(x) = sigma(w^T phi(x))" in doc
    fit_doc = sfgmp.HilbertMap2D.fit_new.__doc__
    assert "Parameters" in fit_doc and "labels" in fit_doc and "Raises" in fit_doc
    assert "Returns" in sfgmp.HilbertMap2D.occupancy_and_gradient.__doc__


def test_concurrent_queries_from_threads_agree_with_serial(ring_map):
    # Queries release the GIL; several Python threads querying one map at once must see
    # exactly what a serial query sees.
    from concurrent.futures import ThreadPoolExecutor

    rng = np.random.default_rng(8)
    batches = [rng.uniform(0, 6, (3000, 2)) for _ in range(8)]
    serial = [ring_map.occupancy_and_gradient(b) for b in batches]
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(ring_map.occupancy_and_gradient, batches))
    for (p0, g0), (p1, g1) in zip(serial, parallel):
        np.testing.assert_array_equal(p0, p1)
        np.testing.assert_array_equal(g0, g1)
