"""sfgmp.set_memory_budget: the process-wide budget every reader and feature builder checks;
what would not fit raises sfgmp.ResourceLimit (a ValueError and a MemoryError) naming the input,
the memory it would need and the budget."""

import numpy as np
import pytest

import sfgmp


@pytest.fixture
def budget():
    """Restores the default budget after the test."""
    yield
    sfgmp.set_memory_budget(None)


def test_sizes_units_and_default(budget):
    sfgmp.set_memory_budget("2G")
    assert sfgmp.memory_budget() == 2 << 30
    sfgmp.set_memory_budget(12345)
    assert sfgmp.memory_budget() == 12345
    sfgmp.set_memory_budget(None)
    default = sfgmp.memory_budget()
    sfgmp.set_memory_budget(0)
    assert sfgmp.memory_budget() == default > 0
    with pytest.raises(ValueError, match="is not a byte size"):
        sfgmp.set_memory_budget("lots")
    with pytest.raises(ValueError, match=">= 0"):
        sfgmp.set_memory_budget(-5)
    with pytest.raises(TypeError):
        sfgmp.set_memory_budget(1.5)


def test_feature_options_are_checked_before_allocating(budget, ring):
    points, labels, _ = ring
    sfgmp.set_memory_budget("1G")
    options = sfgmp.HilbertMapOptions(features="fourier", gamma=2.0, components=200_000_000)
    with pytest.raises(sfgmp.ResourceLimit, match="option components = 200000000") as info:
        sfgmp.HilbertMap2D.fit_new(points, labels, options)
    assert isinstance(info.value, ValueError) and isinstance(info.value, MemoryError)
    assert "memory budget of 1 GiB" in str(info.value)
    with pytest.raises(sfgmp.ResourceLimit, match="option spacing = 1e-05 m"):
        sfgmp.HilbertMap2D.fit_new(points, labels, sfgmp.HilbertMapOptions(spacing=1e-5))


def test_files_are_checked_against_the_budget(budget, ring_map, tmp_path):
    path = tmp_path / "ring.hmap"
    ring_map.save(path)
    sfgmp.set_memory_budget(path.stat().st_size // 2)
    with pytest.raises(sfgmp.ResourceLimit, match="ring.hmap"):
        sfgmp.HilbertMap2D.load(path)
    sfgmp.set_memory_budget(None)
    loaded = sfgmp.HilbertMap2D.load(path)
    np.testing.assert_array_equal(loaded.weights, ring_map.weights)
