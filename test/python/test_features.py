"""Feature maps: values against the kernel they approximate, Jacobians against finite
differences, the sparse support."""

import copy

import numpy as np
import pytest

import sfgmp


def make_features(kind, dim):
    lo, hi = -np.ones(dim), np.ones(dim)
    rng = np.random.default_rng(7)
    if kind == "sparse":
        cls = sfgmp.SparseFeatures2D if dim == 2 else sfgmp.SparseFeatures3D
        return cls((lo, hi), 0.25, 8.0)
    if kind == "fourier":
        cls = sfgmp.RandomFourierFeatures2D if dim == 2 else sfgmp.RandomFourierFeatures3D
        return cls(80, 8.0, seed=3)
    cls = sfgmp.NystromFeatures2D if dim == 2 else sfgmp.NystromFeatures3D
    centres = cls.choose_centres(rng.uniform(-1, 1, (500, dim)), 40, "kmeans", seed=1)
    return cls(centres, 8.0)


@pytest.mark.parametrize("kind", ["sparse", "fourier", "nystrom"])
@pytest.mark.parametrize("dim", [2, 3])
def test_jacobian_matches_finite_differences(kind, dim):
    f = make_features(kind, dim)
    assert f.kind == sfgmp.FeatureKind(kind)
    rng = np.random.default_rng(dim + 10)
    x = rng.uniform(-0.7, 0.7, (8, dim))
    values, jac = f.dense(x, jacobian=True)
    assert values.shape == (8, f.size) and jac.shape == (8, f.size, dim)
    h = 1e-6
    # Sparse features have a kink where they vanish (at the support radius): central
    # differences straddling it are not derivatives, so entries within 1e-4 m of it are skipped.
    smooth = np.ones((len(x), f.size), dtype=bool)
    if kind == "sparse":
        centres = np.array([f.centre(j) for j in range(f.size)])
        dist = np.linalg.norm(x[:, None, :] - centres[None, :, :], axis=2)
        smooth = np.abs(dist - f.radius) > 1e-4
    for k in range(dim):
        e = np.zeros(dim)
        e[k] = h
        fd = (f.dense(x + e) - f.dense(x - e)) / (2 * h)
        np.testing.assert_allclose(jac[:, :, k][smooth], fd[smooth], rtol=0, atol=1e-6)
    # evaluate() gives the same non-zero entries.
    index, v, j = f.evaluate(x[0])
    np.testing.assert_allclose(values[0, index], v, rtol=0, atol=1e-15)
    np.testing.assert_allclose(jac[0, index], j, rtol=0, atol=1e-15)
    assert np.count_nonzero(values[0]) <= f.max_active


@pytest.mark.parametrize("kind", ["sparse", "fourier", "nystrom"])
def test_dot_and_query_weights(kind):
    f = make_features(kind, 2)
    w = np.random.default_rng(2).normal(size=f.size)
    x = np.random.default_rng(3).uniform(-0.7, 0.7, (20, 2))
    v = f.query_weights(w)
    z, grad = f.dot(v, x)
    values, jac = f.dense(x, jacobian=True)
    np.testing.assert_allclose(z, values @ w, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(grad, np.einsum("nmd,m->nd", jac, w), rtol=1e-9, atol=1e-9)


def test_sparse_features_are_the_truncated_rbf():
    f = sfgmp.SparseFeatures2D(((0, 0), (2, 2)), 0.5, 3.0, cutoff=1e-2)
    assert f.blocks.tolist() == [[0, 0]]  # nodes 0..4 on each axis: one block
    assert f.size == sfgmp.SparseFeatures2D.block_edge ** 2
    np.testing.assert_allclose(f.origin, [0.0, 0.0])
    assert f.spacing == 0.5 and f.cutoff == 1e-2 and f.gamma == 3.0
    assert f.radius == pytest.approx(np.sqrt(np.log(100.0) / 3.0))
    x = np.array([0.9, 1.3])
    index, values, _ = f.evaluate(x)
    centres = np.array([f.centre(j) for j in index])
    k = np.exp(-3.0 * np.sum((centres - x) ** 2, axis=1))
    np.testing.assert_allclose(values, (k - 1e-2) / (1 - 1e-2), rtol=1e-12)
    # Every feature within the radius is active, none beyond.
    all_centres = np.array([f.centre(j) for j in range(f.size)])
    inside = np.linalg.norm(all_centres - x, axis=1) < f.radius
    assert set(index) == set(np.flatnonzero(inside))
    with pytest.raises(IndexError):
        f.centre(f.size)


def test_sparse_features_exist_only_where_allocated():
    f = sfgmp.SparseFeatures3D.lattice((0.0, 0.0, 0.0), 0.1, 60.0)
    assert f.size == 0
    index, values, _ = f.evaluate(np.array([1.0, 2.0, 3.0]))
    assert len(index) == 0
    assert f.allocate(np.array([[1.0, 2.0, 3.0]])) > 0
    assert f.allocate(np.array([[1.0, 2.0, 3.0]])) == 0
    index, values, _ = f.evaluate(np.array([1.0, 2.0, 3.0]))
    assert len(index) > 100
    assert f.blocks.shape[1] == 3 and f.size == len(f.blocks) * 512


def test_fourier_features_approximate_the_kernel():
    f = sfgmp.RandomFourierFeatures2D(4000, 2.0, seed=5)
    x = np.array([[0.1, 0.2], [0.4, -0.1], [-0.3, 0.5]])
    phi = f.dense(x)
    approx = phi @ phi.T
    exact = np.exp(-2.0 * np.sum((x[:, None, :] - x[None, :, :]) ** 2, axis=2))
    np.testing.assert_allclose(approx, exact, atol=0.06)
    g = sfgmp.RandomFourierFeatures2D.from_arrays(f.omega, f.phase, f.gamma)
    np.testing.assert_array_equal(g.dense(x), phi)
    np.testing.assert_array_equal(copy.copy(f).dense(x), phi)


def _wall(n, seed):
    rng = np.random.default_rng(seed)
    x = np.column_stack([rng.uniform(-3, 3, n), rng.uniform(-2, 2, n)])
    return x, (np.abs(x[:, 0] - 1.0) < 0.25).astype(int)


def test_supervised_centres_take_labels_and_sit_on_the_wall():
    x, y = _wall(3000, 1)
    c = sfgmp.NystromFeatures2D.choose_centres(x, 12, method="supervised", gamma=2.0, labels=y)
    assert c.shape == (12, 2)
    # Every centre is a data point; the first is on the wall (|x - 1| < 0.25).
    assert all(np.any(np.all(x == row, axis=1)) for row in c)
    assert abs(c[0, 0] - 1.0) < 0.25
    again = sfgmp.NystromFeatures2D.choose_centres(x, 12, "supervised", 0, 0, 2.0, y)
    np.testing.assert_array_equal(c, again)
    with pytest.raises(ValueError, match="label"):
        sfgmp.NystromFeatures2D.choose_centres(x, 12, method="supervised", gamma=2.0)
    with pytest.raises(ValueError, match="labels"):
        sfgmp.NystromFeatures2D.choose_centres(x, 12, method="supervised", gamma=2.0,
                                               labels=y[:10])


def test_nystrom_maps_pick_supervised_centres_in_fit_and_partial_fit():
    x, y = _wall(3000, 2)
    xt, yt = _wall(1000, 3)
    params = dict(features="nystrom", components=16, gamma=2.0, learning_rate=5.0,
                  decay_steps=3.0e4, epochs=5)
    fitted = sfgmp.HilbertMap2D(centres="supervised", **params).fit(x, y)
    uniform = sfgmp.HilbertMap2D(centres="random", **params).fit(x, y)
    assert sfgmp.roc_auc(fitted.occupancy(xt), yt) > sfgmp.roc_auc(uniform.occupancy(xt), yt)
    # partial_fit's first batch chooses the centres from its labels too.
    streamed = sfgmp.HilbertMap2D(centres="supervised", **params).partial_fit(x, y)
    np.testing.assert_array_equal(streamed.features.centres, fitted.features.centres)
    ds = sfgmp.Dataset2D(x, y)
    from_dataset = sfgmp.HilbertMap2D(centres="supervised", **params).partial_fit(ds)
    np.testing.assert_array_equal(from_dataset.features.centres, fitted.features.centres)
    with pytest.raises(ValueError, match="label"):
        sfgmp.HilbertMap2D.make_features(x, sfgmp.HilbertMapOptions(
            features="nystrom", components=16, gamma=2.0, centres="supervised"))


def test_fit_map_keywords_take_their_feature_kinds_defaults():
    x, y = _wall(2000, 4)
    m = sfgmp.fit_map(x, y, features="nystrom", components=20)
    expected = sfgmp.HilbertMapOptions.defaults_for("nystrom")
    expected.components = 20
    assert m.options.to_dict() == expected.to_dict()
    assert m.options.centres == sfgmp.NystromCentres.supervised and m.options.gamma == 2.0
    # The same rule as `sfgmp fit`: a sparse spacing alone brings its gamma.
    o = sfgmp.HilbertMapOptions.with_given(sfgmp.HilbertMapOptions(spacing=0.2), ["spacing"])
    assert o.gamma == pytest.approx(15.0)
    with pytest.raises(ValueError, match="spacng"):
        sfgmp.HilbertMapOptions.with_given(sfgmp.HilbertMapOptions(), ["spacng"])


def test_nystrom_features_reproduce_the_kernel_on_centres():
    centres = sfgmp.NystromFeatures2D.choose_centres(
        np.random.default_rng(0).uniform(0, 1, (300, 2)), 25, method="grid")
    assert centres.shape == (25, 2)
    f = sfgmp.NystromFeatures2D(centres, 5.0)
    phi = f.dense(centres)
    exact = np.exp(-5.0 * np.sum((centres[:, None, :] - centres[None, :, :]) ** 2, axis=2))
    np.testing.assert_allclose(phi @ phi.T, exact, atol=1e-6)
    assert f.normalisation.shape == (25, 25)
