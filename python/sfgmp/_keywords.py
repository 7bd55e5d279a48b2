"""Options by keyword on every call that takes an options struct.

``fit_map(X, y, gamma=60)``, ``coarse_path(m, s, g, time_budget=0.5)``,
``run_comparison(m, pairs, repetitions=2)``, ``render_occupancy(m, pixel_size=0.02)``,
``SfgmpPlanner2D(m, seed=1)``, ``log.to_dataset(seed=0)``, ``random_world(seed=3)``: the keywords
are the fields of the call's options class (the classes generated from the C++ option tables),
set over `options` when both are given. One mechanism, :func:`with_fields`: the options class's
own keyword constructor checks every name, so a misspelt one raises ``TypeError`` naming it, the
closest field and every valid one, prefixed by the call it was given to.
"""

import inspect

from . import _core


def with_fields(owner, cls, options, fields):
    """`options` (or the defaults of `cls`) with `fields` set by keyword.

    ``options`` itself when no field is given. A name that is not a field of `cls`, or a value
    of the wrong type, raises TypeError naming `owner` and what the options class says.
    """
    if not fields:
        return options
    base = options.to_dict() if options is not None else {}
    try:
        return cls(**{**base, **fields})
    except TypeError as error:
        raise TypeError(f"{owner}: {error}") from None


def fields_doc(cls, indent=""):
    """The numpy-style lines documenting the fields of `cls` as keyword parameters, each
    prefixed by `indent`."""
    lines = [f"**fields",
             f"    Any field of {cls.__name__} by keyword, over `options` when both are given:"]
    for name, _cxx, unit, doc, rng in cls.FIELDS:
        extra = "; ".join(x for x in (unit, rng if rng not in ("finite", "a number") else "")
                          if x)
        lines.append(f"    ``{name}``: {doc}" + (f" ({extra})" if extra else ""))
    return "\n".join(indent + line for line in lines)


def _dimension(obj, default=2):
    return getattr(obj, "dimension", default)


def _keyword_call(cpp, owner, options_cls, before, after, summary, qualname):
    """``f(*before, options=None, *after, **fields)`` calling the compiled ``cpp(*before,
    options, *after)`` with the fields of `options_cls` set over `options` (with_fields);
    `before` and `after` are (name, default) pairs (inspect.Parameter.empty: required)."""
    kind = inspect.Parameter.POSITIONAL_OR_KEYWORD
    signature = inspect.Signature(
        [inspect.Parameter(n, kind, default=d) for n, d in before]
        + [inspect.Parameter("options", kind, default=None)]
        + [inspect.Parameter(n, kind, default=d) for n, d in after]
        + [inspect.Parameter("fields", inspect.Parameter.VAR_KEYWORD)])

    def call(*args, **kwargs):
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        a = bound.arguments
        options = with_fields(owner, options_cls, a["options"], a["fields"])
        return cpp(*[a[n] for n, _ in before], options, *[a[n] for n, _ in after])

    call.__signature__ = signature
    call.__name__ = qualname.rsplit(".", 1)[-1]
    call.__qualname__ = qualname
    call.__doc__ = f"{summary}\n\n{fields_doc(options_cls)}\n"
    return call


def _install_init(cls, options_cls, before, summary, after=()):
    """Makes ``cls(*before, options=None, *after, **fields)`` the constructor of the compiled
    class `cls`, whose own constructor takes the same arguments without ``**fields``."""
    cls.__init__ = _keyword_call(cls.__init__, f"{cls.__name__}()", options_cls,
                                 [("self", inspect.Parameter.empty)] + list(before), after,
                                 summary, f"{cls.__name__}.__init__")


def _install_static(cls, name, options_cls, before, after, summary):
    """Makes the static method ``cls.name(*before, options=None, *after, **fields)`` take the
    fields of `options_cls` by keyword (the compiled one takes the same without them)."""
    setattr(cls, name, staticmethod(_keyword_call(getattr(cls, name), f"{cls.__name__}.{name}()",
                                                  options_cls, before, after, summary,
                                                  f"{cls.__name__}.{name}")))


_REQUIRED = inspect.Parameter.empty

for _d in (2, 3):
    _install_init(getattr(_core, f"SfgmpPlanner{_d}D"), getattr(_core, f"SfgmpOptions{_d}D"),
                  [("field", _REQUIRED)],
                  f"An SFGMP planner on `field` with SfgmpOptions{_d}D (`options`, keywords or "
                  "both).")
    _install_init(getattr(_core, f"RkhsPlanner{_d}D"), getattr(_core, f"RkhsOptions{_d}D"),
                  [("field", _REQUIRED)],
                  f"An RKHS planner on `field` with RkhsOptions{_d}D (`options`, keywords or "
                  "both).")
    _install_init(getattr(_core, f"GlobalPlanner{_d}D"), _core.GlobalPlannerOptions, [],
                  "The global stage with GlobalPlannerOptions (`options`, keywords or both); "
                  "body_points: (K, D) robot body points (m), default a point robot.",
                  after=[("body_points", None)])
    if _core.HAVE_OMPL:
        _install_init(getattr(_core, f"OmplPlanner{_d}D"), getattr(_core, f"OmplOptions{_d}D"),
                      [("field", _REQUIRED), ("kind", _REQUIRED)],
                      f"An OMPL planner ('rrtstar', 'prmstar' or 'rrtconnect') on `field` with "
                      f"OmplOptions{_d}D (`options`, keywords or both).")
    _install_init(getattr(_core, f"DistanceCostField{_d}D"), _core.CostFieldOptions,
                  [("world", _REQUIRED)],
                  "The distance cost field of `world` with CostFieldOptions (`options`, "
                  "keywords or both).")
    _install_init(getattr(_core, f"GPPath{_d}D"), getattr(_core, f"GPPathOptions{_d}D"),
                  [("start", _REQUIRED), ("goal", _REQUIRED)],
                  f"A GP path from start to goal with GPPathOptions{_d}D (`options`, keywords or "
                  "both).")


for _d in (2, 3):
    _install_static(getattr(_core, f"GPPath{_d}D"), "from_polyline",
                    getattr(_core, f"GPPathOptions{_d}D"), [("polyline", _REQUIRED)],
                    [("noise", 1e-4)],
                    "A smooth path through the vertices of a polyline (N, D), N >= 2: the "
                    "straight line from the first to the last vertex conditioned on every vertex "
                    "at its normalised arc length with noise variance `noise` (m^2); the ends are "
                    "held with noise 1e-10.")


def evaluate_path(field, path, start=None, goal=None, options=None, signed_distance=None,
                  **fields):
    """Measures a polyline path on a field: max occupancy over the densely sampled path,
    length, success, endpoint errors and (with `signed_distance`) minimum clearance.

    Parameters
    ----------
    field : OccupancyField2D or OccupancyField3D
    path : array_like, shape (N, D), N >= 2
        The polyline (m).
    start, goal : array_like, shape (D,), optional
        Where the path should start and end (default: its own first and last rows).
    options : PathMetricsOptions, optional
    signed_distance : callable or object with a signed_distance method, optional
        x (D,) -> signed distance to the nearest obstacle (m, negative inside). A WorldND is
        evaluated natively; any other callable is called once per sample point.
{fields}

    Returns
    -------
    PathMetrics

    Raises
    ------
    ValueError
        On a path with fewer than 2 rows, non-finite coordinates or a non-positive spacing.
    """
    options = with_fields("evaluate_path()", _core.PathMetricsOptions, options, fields)
    return _core.evaluate_path(field, path, start, goal, options, signed_distance)


def _set_coarse_planner(self, options=None, **fields):
    cpp, cls = _COARSE_PLANNER[type(self)]
    options = with_fields(f"{type(self).__name__}.set_coarse_planner()", cls, options, fields)
    return cpp(self, options)


if _core.HAVE_OMPL:
    _COARSE_PLANNER = {}  # SfgmpPlannerND -> (its compiled set_coarse_planner, options class)
    for _d in (2, 3):
        _planner = getattr(_core, f"SfgmpPlanner{_d}D")
        _COARSE_PLANNER[_planner] = (_planner.set_coarse_planner,
                                     getattr(_core, f"CoarsePathOptions{_d}D"))
        _planner.set_coarse_planner = _set_coarse_planner
    _set_coarse_planner.__doc__ = (
        "Installs coarse_path (RRT-Connect, simplified) as the coarse planner of init = "
        "'coarse', with CoarsePathOptionsND (`options`, keywords or both).\n\n"
        f"{fields_doc(_core.CoarsePathOptions2D)}\n")
    _set_coarse_planner.__qualname__ = "SfgmpPlannerND.set_coarse_planner"


def random_world(options=None, *, dimension=None, **fields):
    """A random world: obstacles placed uniformly, rejection-sampled so that start and goal
    keep options.endpoint_clearance; deterministic for options.seed.

    Parameters
    ----------
    options : WorldOptions2D or WorldOptions3D, optional
        Default: the defaults of the `dimension` (2 unless options say otherwise).
    dimension : {2, 3}, optional
        The world's dimension when `options` is not given (default 2).
{fields}

    Returns
    -------
    World2D or World3D

    Raises
    ------
    TypeError
        For a keyword that is not a WorldOptions field (naming it and the valid ones).
    ValueError
        On options out of range.
    RuntimeError
        When an obstacle cannot be placed in options.max_attempts.
    """
    dim = dimension if dimension is not None else _dimension(options, 2)
    if dim not in (2, 3):
        raise ValueError(f"dimension must be 2 or 3, got {dim!r}")
    cls = getattr(_core, f"WorldOptions{dim}D")
    if options is not None and not isinstance(options, cls):
        raise TypeError(f"random_world(): options must be {cls.__name__} for dimension {dim}, "
                        f"got {type(options).__name__}")
    options = with_fields("random_world()", cls, options, fields)
    return _core.random_world(options if options is not None else cls())


def sample_training_data(world, options=None, **fields):
    """Training data as in §IV-A: occupied points (label 1) uniformly on obstacle boundaries,
    free points (label 0) uniformly in the bounds with signed distance > options.free_margin,
    none inside obstacles; scan ids -1.

    Parameters
    ----------
    world : World2D or World3D
    options : WorldSamplingOptions, optional
{fields}

    Returns
    -------
    Dataset2D or Dataset3D
    """
    options = with_fields("sample_training_data()", _core.WorldSamplingOptions, options, fields)
    return _core.sample_training_data(world, options)


def scans_to_points(scans, options=None, **fields):
    """The labelled points of laser scans (Dataset2D): per beam an occupied point at the return
    and free points along the ray (see ScanSamplingOptions).

    Parameters
    ----------
    scans : list of LaserScan
    options : ScanSamplingOptions, optional
{fields}

    Returns
    -------
    Dataset2D
    """
    options = with_fields("scans_to_points()", _core.ScanSamplingOptions, options, fields)
    return _core.scans_to_points(scans, options)


def _to_dataset(self, options=None, **fields):
    options = with_fields("CarmenLog.to_dataset()", _core.ScanSamplingOptions, options, fields)
    return _cpp_to_dataset(self, options)


_cpp_to_dataset = _core.CarmenLog.to_dataset
_to_dataset.__doc__ = ("scans_to_points(log.scans, options): the labelled points of every scan "
                       "(Dataset2D).\n\nParameters\n----------\noptions : ScanSamplingOptions, "
                       f"optional\n{fields_doc(_core.ScanSamplingOptions)}\n")
_to_dataset.__qualname__ = "CarmenLog.to_dataset"
_core.CarmenLog.to_dataset = _to_dataset


def read_carmen_log(path, lenient=False, options=None, **fields):
    """Reads a CARMEN laser log (see CarmenOptions for the geometry rules).

    Parameters
    ----------
    path : str or os.PathLike
        Used as given when it exists, else looked up in sfgmp.data_dir().
    lenient : bool, default False
        Skip and count malformed lines instead of raising; also set by options.lenient.
    options : CarmenOptions, optional
{fields}

    Returns
    -------
    CarmenLog

    Raises
    ------
    OSError
        When the file is missing or unreadable.
    sfgmp.FormatError
        (a ValueError) On a malformed line (not lenient): "FILE:LINE: what is wrong".
    """
    options = with_fields("read_carmen_log()", _core.CarmenOptions, options, fields)
    return _core.read_carmen_log(path, lenient, options)


def coarse_path(field, start, goal, options=None, **fields):
    """SFGMP's coarse initial path: RRT-Connect until its first solution (or the budget), then
    deterministic simplification (needs the OMPL plugin). Pass result.path as
    SfgmpPlanner.solve(initial=...).

    Parameters
    ----------
    field : OccupancyField2D or OccupancyField3D
    start, goal : array_like, shape (D,)
    options : CoarsePathOptions2D or CoarsePathOptions3D, optional
{fields}

    Returns
    -------
    PlannerResultND
    """
    if not _core.HAVE_OMPL:
        raise ValueError("coarse_path needs the OMPL plugin, which was not built")
    cls = getattr(_core, f"CoarsePathOptions{field.dimension}D")
    options = with_fields("coarse_path()", cls, options, fields)
    return _core.coarse_path(field, start, goal, options)


def render_occupancy(field, window=None, options=None, **fields):
    """Renders p(x) of a 2D field over `window` (default: field.bounds), queried in parallel.

    Parameters
    ----------
    field : OccupancyField2D
    window : Box2D or (lo, hi), optional
    options : RenderOptions, optional
{fields}

    Returns
    -------
    MapImage
        .image is the (H, W, 3) uint8 picture; draw paths and points on it, then save_png().
    """
    options = with_fields("render_occupancy()", _core.RenderOptions, options, fields)
    return _core.render_occupancy(field, window, options)


def run_simulation_study(options=None, progress=None, **fields):
    """Runs the whole §IV-A study (deterministic for given options): a random world, its Hilbert
    map, RKHS on the cost field (Fig. 1), RKHS on the map for each support size (Fig. 3) and
    SFGMP on the map over several seeds (Fig. 4).

    Parameters
    ----------
    options : SimulationOptions, optional
    progress : callable, optional
        Called as progress(fraction, message).
{fields}

    Returns
    -------
    SimulationReport

    Raises
    ------
    ValueError
        On bad options.
    RuntimeError
        When the world cannot be generated.
    """
    options = with_fields("run_simulation_study()", _core.SimulationOptions, options, fields)
    return _core.run_simulation_study(options, progress)


def run_comparison(field, pairs, options=None, progress=None, **fields):
    """Runs every planner options.repetitions times on every start-goal pair, sequentially (the
    paper's Table I; needs the OMPL plugin).

    Parameters
    ----------
    field : OccupancyField2D or OccupancyField3D
    pairs : array_like, shape (K, 2 D), or sequence of (start, goal)
        Start then goal coordinates per row (read_pairs gives this).
    options : ComparisonOptions2D or ComparisonOptions3D, optional
    progress : callable, optional
        Called as progress(fraction, message) as runs finish.
{fields}

    Returns
    -------
    Comparison2D or Comparison3D

    Raises
    ------
    ValueError
        When a start or goal is outside the field's bounds or not finite (an occupied one is a
        failed run, not an error).
    """
    cls = getattr(_core, f"ComparisonOptions{field.dimension}D")
    options = with_fields("run_comparison()", cls, options, fields)
    return _core.run_comparison(field, pairs, options, progress)


def _write_figure_data(self, field, dir, options=None, **fields):
    options = with_fields("Comparison2D.write_figure_data()", _core.FigureOptions, options,
                          fields)
    return _cpp_write_figure_data(self, field, dir, options)


def _octomap_reader(name, cls_name, summary):
    cpp = getattr(_core, name)
    cls = getattr(_core, cls_name)

    def read(path, options=None, **fields):
        return cpp(path, with_fields(f"{name}()", cls, options, fields))

    read.__name__ = read.__qualname__ = name
    read.__doc__ = (f"{summary}\n\nParameters\n----------\npath : str or os.PathLike\n"
                    f"options : {cls_name}, optional\n{fields_doc(cls)}\n\nReturns\n-------\n"
                    "Dataset3D\n\nRaises\n------\nOSError\n    When the file is missing or "
                    "unreadable.\nsfgmp.FormatError\n    When it is truncated, corrupt or not "
                    "an OctoMap file.\n")
    return read


if _core.HAVE_OCTOMAP:
    octomap_to_points = _octomap_reader(
        "octomap_to_points", "OctomapImportOptions",
        "Reads an OctoMap tree (.bt or .ot, OcTree or ColorOcTree) and turns its leaves into "
        "labelled points (scan ids -1); see OctomapImportOptions.")
    scan_graph_to_points = _octomap_reader(
        "scan_graph_to_points", "ScanGraphImportOptions",
        "Reads an OctoMap binary ScanGraph and turns its scans into labelled points (scan s "
        "gets id s); see ScanGraphImportOptions.")

if _core.HAVE_OMPL:
    _cpp_write_figure_data = _core.Comparison2D.write_figure_data
    _write_figure_data.__doc__ = (
        "Writes map.png (the field's occupancy raster) and figures.json (paths, traces, "
        "statistics) into `dir`, what sfgmp.plot.comparison_figures(dir) draws Fig. 6 from; "
        "returns the files written.\n\nParameters\n----------\nfield : OccupancyField2D\n"
        f"dir : str or os.PathLike\noptions : FigureOptions, optional\n"
        f"{fields_doc(_core.FigureOptions)}\n")
    _write_figure_data.__qualname__ = "Comparison2D.write_figure_data"
    _core.Comparison2D.write_figure_data = _write_figure_data

for _function, _cls in ((random_world, "WorldOptions2D"),
                        (evaluate_path, "PathMetricsOptions"),
                        (render_occupancy, "RenderOptions"),
                        (run_simulation_study, "SimulationOptions"),
                        (run_comparison, "ComparisonOptions2D"),
                        (sample_training_data, "WorldSamplingOptions"),
                        (scans_to_points, "ScanSamplingOptions"),
                        (read_carmen_log, "CarmenOptions"),
                        (coarse_path, "CoarsePathOptions2D")):
    _function.__doc__ = _function.__doc__.replace(
        "{fields}", fields_doc(getattr(_core, _cls), "    ") if hasattr(_core, _cls) else "")

__all__ = ["with_fields", "random_world", "sample_training_data", "scans_to_points",
           "read_carmen_log", "coarse_path", "render_occupancy", "run_simulation_study",
           "run_comparison", "evaluate_path"]
if _core.HAVE_OCTOMAP:
    __all__ += ["octomap_to_points", "scan_graph_to_points"]
