"""The Python concurrency contract: the bindings release the GIL, so Python threads call into one
map at once. Queries run alongside queries; a call that trains the map (partial_fit, train,
setting weights) and the calls that read it (queries, planners) exclude each other, each taking
the map's lock once per call: every point of one query sees the same map. scripts/test.sh's tsan
stage runs this file under ThreadSanitizer, where any data race fails the run."""

import threading

import numpy as np
import pytest

import sfgmp

THREADS = 4


def run_threads(*targets):
    """Runs the callables at once; re-raises the first exception any of them raised."""
    errors = []

    def wrap(f):
        def run():
            try:
                f()
            except BaseException as e:  # noqa: BLE001 - reported by the main thread
                errors.append(e)
        return run

    threads = [threading.Thread(target=wrap(f)) for f in targets]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]


@pytest.fixture
def streaming_map(ring):
    """A small map trained on half of ring_world(), and the other half to stream into it."""
    points, labels, _ = ring
    options = sfgmp.HilbertMapOptions(gamma=20.0, spacing=0.2, epochs=1, seed=3, margin=0.5)
    hmap = sfgmp.HilbertMap2D.fit_new(points[::2], labels[::2], options)
    return hmap, points[1::2], labels[1::2]


def test_queries_run_alongside_queries(ring_map):
    x = np.random.default_rng(1).uniform(0.0, 6.0, (20000, 2))
    reference = ring_map.occupancy(x)
    results = [None] * THREADS

    def query(k):
        def f():
            for _ in range(3):
                results[k] = ring_map.occupancy_and_gradient(x)
        return f

    run_threads(*(query(k) for k in range(THREADS)))
    for p, g in results:
        np.testing.assert_array_equal(p, reference)
        assert g.shape == (20000, 2)


def test_each_query_sees_one_version_of_a_map_being_trained(streaming_map):
    hmap, points, labels = streaming_map
    # The same point repeated: within one call every copy must get the same value, which holds
    # only if no SGD step lands in the middle of the call.
    x = np.tile([[2.0, 2.0]], (20000, 1))
    done = threading.Event()
    seen = []

    def train():
        try:
            for k in range(100):
                i = slice(k * 25 % len(points), k * 25 % len(points) + 200)
                hmap.partial_fit(points[i], labels[i])
        finally:
            done.set()

    def query():
        for k in range(1_000_000):
            if k >= 5 and done.is_set():
                break
            p = hmap.occupancy(x)
            assert np.all(p == p[0]), "one query saw several versions of the map"
            seen.append(p[0])

    steps = hmap.steps
    run_threads(train, query, query)
    assert len(seen) >= 10
    assert hmap.steps > steps


def test_planning_while_the_map_is_trained(streaming_map):
    hmap, points, labels = streaming_map
    start, goal = np.array([0.7, 0.7]), np.array([5.3, 5.3])
    results = []

    def plan():
        for seed in range(2):
            planner = sfgmp.SfgmpPlanner2D(hmap, sfgmp.SfgmpOptions2D(seed=seed, max_iterations=40))
            results.append(planner.solve(start, goal))

    def train():
        for k in range(10):
            hmap.partial_fit(points[k * 50:(k + 1) * 50], labels[k * 50:(k + 1) * 50])
            hmap.weights = hmap.weights  # a write of its own
            _ = hmap.copy(), repr(hmap), hmap.steps

    run_threads(plan, plan, train)
    assert len(results) == 4
    for r in results:
        assert np.isfinite(r.path).all() and r.path.shape[1] == 2


def test_training_from_inside_a_reading_call_is_rejected(streaming_map):
    hmap, points, labels = streaming_map
    calls = []

    def callback(record, gp):
        calls.append(hmap.occupancy([1.0, 1.0]))  # reading again from the same call is fine
        hmap.partial_fit(points[:10], labels[:10])  # changing it would wait for itself

    planner = sfgmp.SfgmpPlanner2D(hmap, sfgmp.SfgmpOptions2D(seed=0, max_iterations=5))
    with pytest.raises(RuntimeError, match="cannot be changed .* from inside a call that is reading"):
        planner.solve([0.7, 0.7], [5.3, 5.3], callback=callback)
    assert len(calls) == 1
    # The map is not left locked.
    hmap.partial_fit(points[:10], labels[:10])
