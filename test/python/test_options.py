"""Every options struct: the Python defaults are the C++ in-class defaults (read from the
headers, so the two cannot drift apart), fields are snake_case, repr / kwargs / pickling work."""

import pickle
import re

import numpy as np
import pytest

import sfgmp
from conftest import REPO

CORE = REPO / "core" / "include" / "sfgmp"

# (header, C++ struct, Python class)
STRUCTS = [
    (CORE / "hilbert_map.hpp", "HilbertMapOptions", sfgmp.HilbertMapOptions),
    (CORE / "dataset.hpp", "ScanSamplingOptions", sfgmp.ScanSamplingOptions),
    (CORE / "dataset.hpp", "LaserScan", sfgmp.LaserScan),
    (CORE / "path_metrics.hpp", "PathMetricsOptions", sfgmp.PathMetricsOptions),
    (CORE / "gp_path.hpp", "PathKernel", sfgmp.PathKernel),
    (CORE / "gp_path.hpp", "GPPathOptions", sfgmp.GPPathOptions2D),
    (CORE / "global_planner.hpp", "GlobalPlannerOptions", sfgmp.GlobalPlannerOptions),
    (CORE / "sfgmp_planner.hpp", "SfgmpOptions", sfgmp.SfgmpOptions2D),
    (CORE / "sfgmp_planner.hpp", "SfgmpOptions", sfgmp.SfgmpOptions3D),
    (CORE / "rkhs_planner.hpp", "RkhsOptions", sfgmp.RkhsOptions2D),
    (CORE / "cost_field.hpp", "CostFieldOptions", sfgmp.CostFieldOptions),
    (CORE / "world.hpp", "WorldOptions", sfgmp.WorldOptions2D),
    (CORE / "world.hpp", "WorldSamplingOptions", sfgmp.WorldSamplingOptions),
    (REPO / "experiments" / "include" / "sfgmp" / "experiments" / "simulation.hpp",
     "SimulationOptions", sfgmp.SimulationOptions),
    (CORE / "world.hpp", "Disc", sfgmp.Disc2D),
    (CORE / "world.hpp", "AlignedBox", sfgmp.AlignedBox2D),
    (CORE / "world.hpp", "World", sfgmp.World2D),
    (REPO / "io" / "include" / "sfgmp" / "io" / "carmen.hpp", "CarmenOptions",
     sfgmp.CarmenOptions),
    (REPO / "io" / "include" / "sfgmp" / "io" / "render.hpp", "RenderOptions",
     sfgmp.RenderOptions),
]
if sfgmp.HAVE_OMPL:
    OMPL = REPO / "plugins" / "ompl" / "include" / "sfgmp" / "ompl" / "baselines.hpp"
    COMP = REPO / "experiments" / "include" / "sfgmp" / "experiments" / "comparison.hpp"
    STRUCTS += [(OMPL, "OmplOptions", sfgmp.OmplOptions2D),
                (OMPL, "CoarsePathOptions", sfgmp.CoarsePathOptions2D),
                (COMP, "ComparisonOptions", sfgmp.ComparisonOptions2D),
                (COMP, "FigureOptions", sfgmp.FigureOptions)]
if sfgmp.HAVE_OCTOMAP:
    OCTO = REPO / "plugins" / "octomap_import" / "include" / "sfgmp" / "octomap" / "import.hpp"
    STRUCTS += [(OCTO, "OctomapImportOptions", sfgmp.OctomapImportOptions),
                (OCTO, "ScanGraphImportOptions", sfgmp.ScanGraphImportOptions)]


def snake(name):
    s = re.sub(r"(?<=[a-z0-9])([A-Z])", r"_\1", name).lower()
    return "lambda_" if s == "lambda" else s


def cxx_fields(header, struct):
    """(name, default literal) of every data member of `struct` with an in-class default."""
    text = header.read_text()
    start = re.search(r"struct " + struct + r"\b[^;{]*\{", text)
    assert start, f"struct {struct} not found in {header}"
    depth, i = 1, start.end()
    while depth:
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        i += 1
    body = re.sub(r"//[^\n]*", "", text[start.end():i - 1])
    body = re.sub(r"\{[^{}]*\}\s*(?=\n)", ";", body)  # drop inline function bodies
    fields = []
    for stmt in body.split(";"):
        stmt = " ".join(stmt.split())
        if not stmt or stmt.startswith(("using", "return", "friend", "static")) or "(" in \
                stmt.split("=")[0]:
            continue
        # "type a = 1, b = 2" (several declarators) or "Eigen::Matrix<double, D, D> m = ...".
        m = re.match(r"^((?:[\w:]+(?:<[^=]*>)?\s*)+?)\s*(\w+\s*(?:=.*)?)$", stmt)
        if not m:
            continue
        declarators = m.group(2)
        if "<" in declarators or "(" in declarators or "{" in declarators:
            parts = [declarators]  # one declarator with a complex initialiser
        else:
            parts = declarators.split(",")
        for part in parts:
            name, _, value = part.partition("=")
            fields.append((name.strip(), value.strip() or None))
    return fields


def cxx_enums():
    """{Enum::Name: int} of every enum class in the project's headers."""
    values = {}
    for header in REPO.glob("*/include/sfgmp/**/*.h*"):
        pass
    headers = list((REPO / "core").glob("include/**/*.h*")) + \
        list((REPO / "io").glob("include/**/*.h*")) + \
        list((REPO / "experiments").glob("include/**/*.h*")) + \
        list((REPO / "plugins").glob("*/include/**/*.h*"))
    for header in headers:
        text = re.sub(r"//[^\n]*", "", header.read_text())
        for m in re.finditer(r"enum class (\w+)[^{;]*\{([^}]*)\}", text):
            n = 0
            for item in m.group(2).split(","):
                item = item.strip()
                if not item:
                    continue
                key, _, value = item.partition("=")
                n = int(value) if value.strip() else n
                values[f"{m.group(1)}::{key.strip()}"] = n
                n += 1
    return values


ENUMS = cxx_enums()


def expected_value(literal):
    """The Python value of a C++ default literal, or NotImplemented when it is not a scalar."""
    lit = literal.replace("'", "")
    if lit in ("true", "false"):
        return lit == "true"
    if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", lit):
        return float(lit)
    if lit in ENUMS:
        return ("enum", ENUMS[lit])
    return NotImplemented


@pytest.mark.parametrize("header, struct, cls", STRUCTS,
                         ids=[f"{s[2].__name__}" for s in STRUCTS])
def test_defaults_match_the_cxx_header(header, struct, cls):
    obj = cls()
    fields = cxx_fields(header, struct)
    assert fields, struct
    names = set(obj.to_dict())
    checked = 0
    for name, literal in fields:
        py = snake(name)
        assert py in names, f"{cls.__name__} lacks field {py} (C++ {struct}::{name})"
        if literal is None:
            continue
        want = expected_value(literal)
        if want is NotImplemented:
            continue
        got = getattr(obj, py)
        if isinstance(want, tuple):
            assert int(got) == want[1], (py, got, literal)
        else:
            assert got == pytest.approx(want, rel=1e-15, abs=0), (py, got, literal)
        checked += 1
    # Every Python field is a C++ field.
    assert names == {snake(n) for n, _ in fields}


@pytest.mark.parametrize("cls", [s[2] for s in STRUCTS], ids=[s[2].__name__ for s in STRUCTS])
def test_repr_kwargs_copy_pickle(cls):
    obj = cls()
    r = repr(obj)
    assert r.startswith(cls.__name__ + "(") and r.endswith(")")
    assert "Parameters\n----------" in cls.__doc__
    again = cls(**obj.to_dict())
    assert again == obj
    assert pickle.loads(pickle.dumps(obj)) == obj
    assert obj.copy() == obj
    with pytest.raises(TypeError, match="unexpected keyword"):
        cls(no_such_field=1)
    with pytest.raises(TypeError):
        cls(1)  # fields are keyword-only


def test_enum_fields_accept_strings():
    assert sfgmp.PathKernel(type="matern52").type == sfgmp.KernelType.matern52
    assert sfgmp.HilbertMapOptions(centres="grid").centres == sfgmp.NystromCentres.grid
    # Every centre method has a Python value (the Nystrom defaults use "supervised").
    for name in ("kmeans", "grid", "random", "greedy", "supervised"):
        assert sfgmp.HilbertMapOptions(centres=name).centres.name == name
    nystrom = sfgmp.HilbertMapOptions.defaults_for("nystrom")
    assert nystrom.centres == sfgmp.NystromCentres.supervised
    assert sfgmp.PlannerStatus("timeout") == sfgmp.PlannerStatus.timeout
    with pytest.raises(ValueError):
        sfgmp.PathKernel(type="cubic")


def test_array_fields_are_checked():
    o = sfgmp.WorldOptions2D()
    np.testing.assert_array_equal(o.start_fraction, [0.1, 0.1])
    o.start_fraction = [0.2, 0.3]
    np.testing.assert_array_equal(o.start_fraction, [0.2, 0.3])
    with pytest.raises(ValueError, match=r"start_fraction must have shape \(2,\)"):
        o.start_fraction = [0.2, 0.3, 0.4]
    with pytest.raises(ValueError, match="finite"):
        o.goal_fraction = [np.nan, 0.5]


TABLED = [s[2] for s in STRUCTS if hasattr(s[2], "FIELDS")]


@pytest.mark.parametrize("cls", TABLED, ids=[c.__name__ for c in TABLED])
def test_generated_from_the_option_table(cls):
    """The class is generated from its C++ option table: one attribute per table field, in
    table order, each documented with the table's doc and unit; out-of-range values are refused
    by validate() with the table's range."""
    names = [f[0] for f in cls.FIELDS]
    assert list(cls().to_dict()) == names
    for py_name, cxx_name, unit, doc, rng in cls.FIELDS:
        attr_doc = getattr(cls, py_name).__doc__
        assert doc in attr_doc and (not unit or unit in attr_doc), (py_name, attr_doc)
        assert f"{py_name} :" in cls.__doc__
    assert len(TABLED) >= 10


def test_validate_reports_the_table_range():
    o = sfgmp.SfgmpOptions2D(batch_size=0)
    with pytest.raises(ValueError, match=r"SfgmpOptions::batchSize must be >= 1, got 0"):
        o.validate()
    o = sfgmp.HilbertMapOptions(gamma=-1)
    with pytest.raises(ValueError, match=r"HilbertMapOptions::gamma must be > 0, got -1$"):
        o.validate()
