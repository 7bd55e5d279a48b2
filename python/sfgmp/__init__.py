"""sfgmp: stochastic functional gradient motion planning on continuous occupancy maps.

Python bindings of the sfgmp C++ library (Francis, Ott & Ramos, "Stochastic Functional Gradient
for Motion Planning in Continuous Occupancy Maps", ICRA 2017): Hilbert maps (Ramos & Ott, RSS
2015), GP paths, the SFGMP planner, the RKHS baseline (Marinho et al., RSS 2016), simulated
worlds, path and classification metrics, the project's file formats and, when they were built,
the OMPL baselines and the OctoMap importer.

Conventions
-----------
* Classes come in a 2D and a 3D flavour (``HilbertMap2D`` / ``HilbertMap3D``, ...); the helpers
  :func:`fit_map` and :func:`plan` pick one from the data.
* Points are ``(N, D)`` float64 arrays; other dtypes and memory orders are converted with a
  copy. A wrong shape or a non-finite value raises ``ValueError`` naming the argument.
* Options structs take their fields as keywords (``HilbertMapOptions(gamma=80.0)``), have the
  C++ defaults, and print as ``Name(field=value, ...)``. Every call and constructor that takes
  an options struct also takes its fields as keywords, over `options` when both are given
  (``fit_map(X, y, gamma=60)``, ``SfgmpPlanner2D(m, seed=1)``, ``log.to_dataset(seed=0)``); a
  name that is no field raises ``TypeError`` naming it, the closest field and the valid ones.
* A missing or unreadable file raises ``OSError`` (``FileNotFoundError`` ...); a file whose
  content is malformed raises :class:`FormatError`, a ``ValueError``.
* A planner's failure is a status (``result.status``), not an exception.
* Computations release the GIL and batch queries run on all cores. Threads may share a map:
  each call takes the map's reader-writer lock once (queries and planners together,
  ``partial_fit`` / ``train`` alone), so every point of one call sees one version of the map.
* Sizes read from files and options are checked against :func:`set_memory_budget` before
  allocating; what would not fit raises :class:`ResourceLimit` (a ``ValueError`` and a
  ``MemoryError``) naming the input, the memory it needs and the budget.

Examples
--------
>>> import numpy as np, sfgmp
>>> world = sfgmp.random_world(sfgmp.WorldOptions2D(seed=1))
>>> data = sfgmp.sample_training_data(world)
>>> hmap = sfgmp.fit_map(data, options=sfgmp.HilbertMapOptions(seed=1))
>>> result = sfgmp.plan(hmap, world.start, world.goal)
>>> result.status, result.metrics.max_occupancy
"""

from . import _core
from ._core import *  # noqa: F401,F403  (the public API is the compiled module's)
from ._core import FormatError, HAVE_OCTOMAP, HAVE_OMPL, NotFittedError, __version__
from . import _estimator  # noqa: F401  (HilbertMap2D / 3D become scikit-learn estimators)
from . import _keywords  # options by keyword on every call and planner constructor
from ._keywords import (coarse_path, evaluate_path, random_world,  # noqa: F401
                        read_carmen_log, render_occupancy, run_simulation_study, sample_training_data,
                        scans_to_points, with_fields as _with_fields)

if HAVE_OMPL:
    from ._keywords import run_comparison  # noqa: F401

if HAVE_OCTOMAP:
    from ._keywords import octomap_to_points, scan_graph_to_points  # noqa: F401

__all__ = [name for name in dir(_core) if not name.startswith("_")]
__all__ += ["fit_map", "plan", "__version__"]


def _dimension(points, labels=None):
    """The dimension (2 or 3) of a dataset object or an (N, D) array."""
    if isinstance(points, (_core.Dataset2D, _core.Dataset3D)):
        return points.dimension
    import numpy as np

    shape = np.shape(points)
    if len(shape) != 2 or shape[1] not in (2, 3):
        raise ValueError(f"points must have shape (N, 2) or (N, 3), got shape {shape}")
    return shape[1]


def fit_map(points, labels=None, options=None, scan=None, **fields):
    """Fits a new Hilbert map of the data's dimension.

    ``HilbertMap2D.fit_new`` or ``HilbertMap3D.fit_new``, chosen by ``points.shape[1]`` (or the
    dataset's type). Options may be given as an object, as keywords, or both (keywords win):
    ``fit_map(X, y, gamma=60)``. Keywords alone set those fields over the defaults of their
    feature kind and of the dataset's resolution, as ``sfgmp fit`` does
    (``HilbertMapOptions.with_given``): ``fit_map(X, y, features="nystrom")`` is a 300-centre
    Nystrom map with gamma 2.

    Parameters
    ----------
    points : array_like, shape (N, 2) or (N, 3), or Dataset2D / Dataset3D
        Training positions (m), or a dataset (then `labels` and `scan` stay None).
    labels : array_like, shape (N,)
        1 = occupied, 0 or -1 = free.
    options : HilbertMapOptions, optional
    scan : array_like of int, shape (N,), optional
    **fields
        HilbertMapOptions fields by keyword (gamma=60, features="fourier", ...).

    Returns
    -------
    HilbertMap2D or HilbertMap3D
    """
    if options is None and fields:
        # Only some fields given: the defaults of their feature kind and of the data's
        # resolution for the rest, as `sfgmp fit` does.
        values = _with_fields("fit_map()", _core.HilbertMapOptions, None, fields)
        resolution = getattr(points, "resolution", 0.0) if isinstance(
            points, (_core.Dataset2D, _core.Dataset3D)) else 0.0
        options = _core.HilbertMapOptions.with_given(values, list(fields), resolution)
    else:
        options = _with_fields("fit_map()", _core.HilbertMapOptions, options, fields)
    cls = _core.HilbertMap2D if _dimension(points) == 2 else _core.HilbertMap3D
    return cls.fit_new(points, labels, options, scan)


def plan(field, start, goal, options=None, *, planner=None, initial=None, callback=None,
         **fields):
    """Plans a path from `start` to `goal` on an occupancy field.

    Parameters
    ----------
    field : OccupancyField2D or OccupancyField3D
        A Hilbert map, a cost field, ...
    start, goal : array_like, shape (D,)
    options : SfgmpOptionsND, RkhsOptionsND or OmplOptionsND, optional
        Also selects the planner when `planner` is None (default: SFGMP with default options).
    planner : {"sfgmp", "rkhs", "rrtstar", "prmstar", "rrtconnect"}, optional
    initial : array_like, shape (N, D), or GPPathND, optional
        SFGMP only: the initial path (polyline or GP prior mean). Default: ``options.init``,
        ``"auto"``: the straight line when it is collision-free, else the corridors of the
        global stage (a lattice search on the map), each refined, the best kept; ``"coarse"``
        (a simplified RRT-Connect path) needs the OMPL plugin. ``result.init`` says which was
        used and what it cost.
    callback : callable, optional
        SFGMP / RKHS: called after every iteration with (IterationRecord, path).
    **fields
        Fields of the planner's options by keyword (``plan(m, s, g, seed=1)``), over
        `options` when both are given.

    Returns
    -------
    PlannerResultND (SfgmpResultND / RkhsResultND)
        ``.status``, ``.path`` (N, D), ``.metrics``, ``.trace``, ...
    """
    suffix = f"{field.dimension}D"
    if planner is None:
        planner = "sfgmp" if options is None else _core.planner_for_options(options)
    planner = _core.planner_name(str(planner).lower())  # ValueError unless a known, built planner
    kind = {"sfgmp": "SfgmpOptions", "rkhs": "RkhsOptions"}.get(planner, "OmplOptions")
    options = _with_fields("plan()", getattr(_core, kind + suffix), options, fields)
    if planner == "sfgmp":
        sfgmp_planner = getattr(_core, "SfgmpPlanner" + suffix)(field, options)
        if initial is None and str(sfgmp_planner.options.init) == "coarse":
            if not HAVE_OMPL:
                raise ValueError("init='coarse' needs the OMPL plugin, which was not built")
            sfgmp_planner.set_coarse_planner()
        return sfgmp_planner.solve(start, goal, initial=initial, callback=callback)
    if initial is not None:
        raise ValueError(f"initial is an SFGMP option; planner {planner!r} takes none")
    if planner == "rkhs":
        return getattr(_core, "RkhsPlanner" + suffix)(field, options).solve(
            start, goal, callback=callback)
    if callback is not None:
        raise ValueError(f"planner {planner!r} takes no callback")
    ompl_planner = getattr(_core, "OmplPlanner" + suffix)(
        field, _core.PlannerKind(planner), options)
    return ompl_planner.solve(start, goal)
