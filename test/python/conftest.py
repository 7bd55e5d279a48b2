"""Shared fixtures of the Python test suite.

Run with warnings as errors, against the build tree or an installed package:

    PYTHONPATH=build/python python -m pytest -W error test/python
"""

import pathlib

import numpy as np
import pytest

import sfgmp

REPO = pathlib.Path(__file__).resolve().parents[2]


def data_dir():
    """The shared datasets folder, found as every sfgmp tool finds it (sfgmp.data_dir)."""
    return pathlib.Path(sfgmp.data_dir())


def ring_world(n_wall=400, n_free=1600, seed=0):
    """Labelled points of a known 2D geometry: the square room [0, 6]^2 with a disc of radius 1
    at (3, 3). Occupied points lie on the disc's boundary and on the room's walls; free points
    are uniform in the room at least 0.2 m from every boundary. Returns (points, labels, truth)
    where truth(x) is the signed distance to the nearest boundary (positive in free space)."""
    rng = np.random.default_rng(seed)
    centre, radius = np.array([3.0, 3.0]), 1.0
    a = rng.uniform(0.0, 2.0 * np.pi, n_wall // 2)
    disc = centre + radius * np.c_[np.cos(a), np.sin(a)]
    s = rng.uniform(0.0, 6.0, n_wall // 2)
    side = rng.integers(0, 4, n_wall // 2)
    walls = np.where(side[:, None] == 0, np.c_[s, np.zeros_like(s)],
                     np.where(side[:, None] == 1, np.c_[s, np.full_like(s, 6.0)],
                              np.where(side[:, None] == 2, np.c_[np.zeros_like(s), s],
                                       np.c_[np.full_like(s, 6.0), s])))

    def truth(x):
        x = np.atleast_2d(x)
        d_disc = np.linalg.norm(x - centre, axis=1) - radius
        d_wall = np.min(np.c_[x[:, 0], 6.0 - x[:, 0], x[:, 1], 6.0 - x[:, 1]], axis=1)
        return np.minimum(d_disc, d_wall)

    free = rng.uniform(0.0, 6.0, (4 * n_free, 2))
    free = free[truth(free) > 0.2][:n_free]
    points = np.vstack([disc, walls, free])
    labels = np.r_[np.ones(len(disc) + len(walls)), np.zeros(len(free))]
    return points, labels, truth


@pytest.fixture(scope="session")
def ring():
    """(points, labels, truth) of ring_world()."""
    return ring_world()


@pytest.fixture(scope="session")
def ring_map(ring):
    """A sparse-feature Hilbert map fitted on ring_world()."""
    points, labels, _ = ring
    options = sfgmp.HilbertMapOptions(gamma=20.0, spacing=0.2, epochs=5, seed=3, margin=0.5)
    return sfgmp.HilbertMap2D.fit_new(points, labels, options)


@pytest.fixture(scope="session")
def fixture_world():
    """The C++ planning tests' fixture world (test/fixtures/worlds.hpp): 6 m x 4 m, one disc
    slightly off the start-goal line and one box beside it."""
    return sfgmp.World2D(
        bounds=((0.0, 0.0), (6.0, 4.0)),
        discs=[sfgmp.Disc2D(centre=[3.0, 2.25], radius=0.6)],
        boxes=[sfgmp.AlignedBox2D(centre=[4.8, 0.8], half_size=[0.4, 0.4])],
        start=[0.7, 2.0], goal=[5.3, 2.0])


@pytest.fixture(scope="session")
def world_map(fixture_world):
    """fixture_world's Hilbert map, built as the C++ fixture builds it."""
    data = sfgmp.sample_training_data(fixture_world, sfgmp.WorldSamplingOptions(seed=5))
    options = sfgmp.HilbertMapOptions(gamma=10.0, spacing=0.2, margin=0.5, epochs=5)
    return sfgmp.HilbertMap2D.fit_new(data, options=options)


@pytest.fixture(scope="session")
def two_disc_world():
    """A 10 m x 10 m world whose straight start-goal line runs deep through a disc: a
    straight-line SFGMP start does not escape it, a sampling-based initial path does."""
    return sfgmp.World2D(
        bounds=((0.0, 0.0), (10.0, 10.0)),
        discs=[sfgmp.Disc2D(centre=[4.0, 4.5], radius=1.2),
               sfgmp.Disc2D(centre=[6.5, 6.0], radius=1.0)],
        start=[1.0, 1.0], goal=[9.0, 9.0])


@pytest.fixture(scope="session")
def two_disc_map(two_disc_world):
    """A Hilbert map fitted on §IV-A training data of two_disc_world."""
    data = sfgmp.sample_training_data(
        two_disc_world, sfgmp.WorldSamplingOptions(seed=2, free_density=6.0))
    options = sfgmp.HilbertMapOptions(gamma=10.0, spacing=0.25, epochs=5, seed=1)
    return sfgmp.HilbertMap2D.fit_new(data, options=options)
