"""Argument checking: wrong shapes, NaN, bad labels raise ValueError naming the argument; other
dtypes and memory orders are converted."""

import numpy as np
import pytest

import sfgmp


@pytest.mark.parametrize("bad, shape", [
    (np.zeros((5, 3)), r"\(5, 3\)"),
    (np.zeros(5), r"\(5,\)"),
    (np.zeros((2, 2, 2)), r"\(2, 2, 2\)"),
    (np.zeros((0,)), r"\(0,\)"),
])
def test_wrong_query_shape_raises(ring_map, bad, shape):
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\).*got shape " + shape):
        ring_map.occupancy(bad)
    with pytest.raises(ValueError, match="points"):
        ring_map.occupancy_and_gradient(bad)


def test_non_finite_queries_raise(ring_map):
    x = np.ones((4, 2))
    x[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"points\[2, 1\] is nan"):
        ring_map.occupancy(x)
    x[2, 1] = np.inf
    with pytest.raises(ValueError, match=r"points\[2, 1\] is inf"):
        ring_map.occupancy_and_gradient(x)
    with pytest.raises(ValueError, match="finite"):
        ring_map.logit([np.nan, 1.0])


def test_not_numbers_raise(ring_map):
    with pytest.raises(ValueError, match="points must be an array, got None"):
        ring_map.occupancy(None)
    with pytest.raises(ValueError, match="points"):
        ring_map.occupancy([[1.0, 2.0], [3.0]])  # ragged
    with pytest.raises(ValueError, match="real numbers"):
        ring_map.occupancy(np.ones((2, 2), dtype=complex))
    with pytest.raises(ValueError, match="real numbers"):
        ring_map.occupancy(np.array([["a", "b"]]))


def test_fit_argument_errors():
    pts = np.random.default_rng(0).uniform(size=(10, 2))
    with pytest.raises(ValueError, match=r"labels must have shape \(10,\)"):
        sfgmp.HilbertMap2D.fit_new(pts, np.ones(9))
    with pytest.raises(ValueError, match=r"labels\[3\] is 0\.5"):
        sfgmp.HilbertMap2D.fit_new(pts, np.r_[np.ones(3), 0.5, np.zeros(6)])
    with pytest.raises(ValueError, match=r"labels\[0\] is 2"):
        sfgmp.HilbertMap2D.fit_new(pts, np.full(10, 2))
    with pytest.raises(ValueError, match="labels are required"):
        sfgmp.HilbertMap2D.fit_new(pts)
    bad = pts.copy()
    bad[4, 0] = np.nan
    with pytest.raises(ValueError, match=r"points\[4, 0\] is nan"):
        sfgmp.HilbertMap2D.fit_new(bad, np.ones(10))
    with pytest.raises(ValueError, match=r"points must have shape \(N, 3\)"):
        sfgmp.HilbertMap3D.fit_new(pts, np.ones(10))
    with pytest.raises(ValueError, match="no training points"):
        sfgmp.HilbertMap2D.fit_new(np.zeros((0, 2)), np.zeros(0))
    with pytest.raises(ValueError, match=r"scan\[1\] is 0\.5"):
        sfgmp.HilbertMap2D.fit_new(pts, np.ones(10), scan=np.r_[0, 0.5, np.zeros(8)])
    with pytest.raises(ValueError, match=r"shape \(N, 2\) or \(N, 3\)"):
        sfgmp.fit_map(np.zeros((4, 5)), np.ones(4))


def test_other_dtypes_and_orders_are_converted(ring_map):
    x = np.random.default_rng(2).uniform(0, 6, (40, 2))
    expected = ring_map.occupancy(x)
    np.testing.assert_array_equal(ring_map.occupancy(np.asfortranarray(x)), expected)
    np.testing.assert_array_equal(ring_map.occupancy(x.tolist()), expected)
    strided = np.empty((80, 2))
    strided[::2] = x
    np.testing.assert_array_equal(ring_map.occupancy(strided[::2]), expected)
    f32 = x.astype(np.float32)
    np.testing.assert_array_equal(ring_map.occupancy(f32), ring_map.occupancy(f32.astype(float)))
    ints = np.array([[1, 2], [3, 4]])
    np.testing.assert_array_equal(ring_map.occupancy(ints), ring_map.occupancy(ints.astype(float)))
    # An empty query is fine.
    assert ring_map.occupancy(np.zeros((0, 2))).shape == (0,)
    p, g = ring_map.occupancy_and_gradient(np.zeros((0, 2)))
    assert p.shape == (0,) and g.shape == (0, 2)


def test_outputs_are_fresh_float64_arrays(ring_map):
    x = np.ones((3, 2))
    p, g = ring_map.occupancy_and_gradient(x)
    assert p.dtype == np.float64 and g.dtype == np.float64
    assert p.flags.c_contiguous and g.flags.c_contiguous and p.flags.writeable
    single_p, single_g = ring_map.occupancy_and_gradient(x[0])
    assert isinstance(single_p, float) and single_g.shape == (2,)


def test_box_conversions():
    b = sfgmp.Box2D([0, 1], [2, 3])
    lo, hi = b
    np.testing.assert_array_equal(lo, [0, 1])
    np.testing.assert_array_equal(b.size(), [2, 2])
    assert b.contains([1.0, 2.0]) and not b.contains([3.0, 2.0])
    np.testing.assert_array_equal(b.contains([[1.0, 2.0], [3.0, 2.0]]), [True, False])
    assert b == sfgmp.Box2D(((0, 1), (2, 3)))
    assert repr(b) == "Box2D(lo=[0.0, 1.0], hi=[2.0, 3.0])"
    with pytest.raises(ValueError, match="hi must be >= lo"):
        sfgmp.Box2D([1, 1], [0, 2])
    with pytest.raises(ValueError, match=r"lo must have shape \(2,\)"):
        sfgmp.Box2D([0, 1, 2], [2, 3])


def test_dataset_checks():
    with pytest.raises(ValueError, match="labels"):
        sfgmp.Dataset2D(np.zeros((3, 2)), [1, 0])
    d = sfgmp.Dataset2D(np.arange(8.0).reshape(4, 2), [1, -1, 0, True])
    np.testing.assert_array_equal(d.labels, [1, 0, 0, 1])
    np.testing.assert_array_equal(d.scan, [-1, -1, -1, -1])
    sub = d.select([True, False, True, False])
    np.testing.assert_array_equal(sub.points, [[0, 1], [4, 5]])
    with pytest.raises(ValueError, match="mask"):
        d.select([True])
    d.append(sub)
    assert len(d) == 6
    assert repr(d) == "Dataset2D(n=6, occupied=3, free=3)"
    np.testing.assert_array_equal(d.bounds.hi, [6, 7])
    with pytest.raises(ValueError):
        sfgmp.Dataset2D(np.zeros((0, 2)), np.zeros(0)).bounds
