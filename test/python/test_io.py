"""Files through the Python API: map and dataset round trips, truncated / corrupt / missing
files, the CARMEN reader, and the error types (OSError for the file system, FormatError — a
ValueError — for malformed content)."""

import os

import numpy as np
import pytest

import sfgmp
from conftest import data_dir


def test_map_save_load_round_trip_is_exact(ring_map, tmp_path):
    path = tmp_path / "ring.hmap"
    ring_map.save(path)
    loaded = sfgmp.HilbertMap2D.load(path)
    np.testing.assert_array_equal(loaded.weights, ring_map.weights)
    x = np.random.default_rng(0).uniform(-0.5, 6.5, (500, 2))
    np.testing.assert_array_equal(loaded.occupancy(x), ring_map.occupancy(x))
    p0, g0 = ring_map.occupancy_and_gradient(x)
    p1, g1 = loaded.occupancy_and_gradient(x)
    np.testing.assert_array_equal(g0, g1)
    assert loaded.options == ring_map.options
    assert loaded.bounds == ring_map.bounds
    assert loaded.steps == ring_map.steps
    # load_map picks the dimension from the file; str paths work too.
    any_map = sfgmp.load_map(str(path))
    assert isinstance(any_map, sfgmp.HilbertMap2D)
    with pytest.raises(sfgmp.FormatError):
        sfgmp.HilbertMap3D.load(path)


@pytest.mark.parametrize("kind", ["fourier", "nystrom"])
def test_dense_feature_maps_round_trip(kind, ring, tmp_path):
    points, labels, _ = ring
    options = sfgmp.HilbertMapOptions(features=kind, components=60, gamma=3.0, epochs=1, seed=2)
    hmap = sfgmp.HilbertMap2D.fit_new(points, labels, options)
    path = tmp_path / f"{kind}.hmap"
    hmap.save(path)
    loaded = sfgmp.load_map(path)
    x = np.random.default_rng(1).uniform(0, 6, (100, 2))
    np.testing.assert_array_equal(loaded.occupancy(x), hmap.occupancy(x))


def test_truncated_and_corrupt_map_files_raise(ring_map, tmp_path):
    path = tmp_path / "ring.hmap"
    ring_map.save(path)
    blob = path.read_bytes()
    for size in (0, 7, 40, len(blob) // 2, len(blob) - 1):
        cut = tmp_path / f"cut{size}.hmap"
        cut.write_bytes(blob[:size])
        with pytest.raises(sfgmp.FormatError) as info:
            sfgmp.load_map(cut)
        assert isinstance(info.value, ValueError)
        assert str(cut) in str(info.value)
    corrupt = bytearray(blob)
    corrupt[len(blob) // 2] ^= 0x5A
    bad = tmp_path / "corrupt.hmap"
    bad.write_bytes(bytes(corrupt))
    with pytest.raises(ValueError):
        sfgmp.HilbertMap2D.load(bad)


def test_missing_files_raise_oserror(tmp_path):
    missing = tmp_path / "nope.hmap"
    with pytest.raises(FileNotFoundError) as info:
        sfgmp.load_map(missing)
    assert info.value.filename == str(missing)
    with pytest.raises(FileNotFoundError):
        sfgmp.load_dataset(tmp_path / "nope.hds")
    with pytest.raises(FileNotFoundError):
        sfgmp.read_carmen_log(tmp_path / "nope.log")
    with pytest.raises(IsADirectoryError):
        sfgmp.load_map(tmp_path)


def test_save_into_a_missing_folder_raises_oserror(ring_map, tmp_path):
    with pytest.raises(FileNotFoundError):
        ring_map.save(tmp_path / "no" / "such" / "dir" / "m.hmap")


def test_save_never_leaves_a_half_written_file(ring_map, tmp_path):
    path = tmp_path / "m.hmap"
    ring_map.save(path)
    first = path.read_bytes()
    ring_map.save(path)  # overwrite in place
    assert path.read_bytes() == first
    assert sorted(os.listdir(tmp_path)) == ["m.hmap"]  # no temporary file left behind


@pytest.mark.parametrize("suffix", [".hds", ".csv"])
@pytest.mark.parametrize("dim", [2, 3])
def test_dataset_round_trip(suffix, dim, tmp_path):
    rng = np.random.default_rng(dim)
    points = rng.normal(size=(50, dim))
    labels = rng.integers(0, 2, 50)
    scan = rng.integers(-1, 5, 50)
    cls = sfgmp.Dataset2D if dim == 2 else sfgmp.Dataset3D
    data = cls(points, labels, scan)
    assert len(data) == 50 and data.labels.dtype == np.int32
    path = tmp_path / f"data{suffix}"
    data.save(path)
    assert sfgmp.dataset_dimension(path) == dim
    loaded = sfgmp.load_dataset(path)
    assert isinstance(loaded, cls)
    np.testing.assert_array_equal(loaded.points, points)  # CSV keeps round-trip digits
    np.testing.assert_array_equal(loaded.labels, labels)
    np.testing.assert_array_equal(loaded.scan, scan)
    again = cls.load(path)
    np.testing.assert_array_equal(again.points, points)


def test_truncated_dataset_and_bad_csv_raise(tmp_path):
    data = sfgmp.Dataset2D(np.zeros((10, 2)), np.ones(10))
    path = tmp_path / "d.hds"
    data.save(path)
    blob = path.read_bytes()
    (tmp_path / "cut.hds").write_bytes(blob[:-3])
    with pytest.raises(sfgmp.FormatError):
        sfgmp.load_dataset(tmp_path / "cut.hds")
    csv = tmp_path / "bad.csv"
    csv.write_text("x,y,label\n1,2,1\n3,oops,0\n")
    with pytest.raises(sfgmp.FormatError, match=r"bad\.csv:3"):
        sfgmp.Dataset2D.load(csv)
    with pytest.raises(sfgmp.FormatError):
        sfgmp.Dataset3D.load(path)  # a 2D file


def write_log(path, lines):
    path.write_text("".join(line + "\n" for line in lines))


def test_carmen_reader_geometry_and_errors(tmp_path):
    log = tmp_path / "tiny.log"
    write_log(log, [
        "# a comment",
        "ODOM 0 0 0 0 0 0 1.0 host 1.0",
        "FLASER 3 1.0 2.0 81.83 1.0 2.0 0.5 1.0 2.0 0.5 12.5 host 12.6",
        "FLASER 3 1.5 1.5 1.5 0.0 0.0 0.0 0.0 0.0 0.0 13.5 host 13.6",
    ])
    result = sfgmp.read_carmen_log(log)
    assert len(result) == 2 and result.scan_lines == [3, 4]
    scan = result.scans[0]
    assert (scan.x, scan.y, scan.theta) == (1.0, 2.0, 0.5)
    # n FLASER beams span 180 degrees: beam i at -90 deg + i * 180 / n.
    np.testing.assert_allclose(scan.angles, np.radians([-90.0, -30.0, 30.0]), atol=1e-12)
    np.testing.assert_array_equal(scan.ranges, [1.0, 2.0, 81.83])
    assert scan.max_range == 80.0 and scan.timestamp == 12.5
    data = result.to_dataset(sfgmp.ScanSamplingOptions(seed=1))
    assert isinstance(data, sfgmp.Dataset2D)
    assert set(np.unique(data.scan)) == {0, 1}
    # The occupied points are the returns (the no-return beam gives none).
    occupied = data.points[(data.labels == 1) & (data.scan == 0)]
    hits = np.array([[1.0, 2.0]]) + np.c_[[1.0, 2.0]] * np.c_[np.cos(0.5 + scan.angles[:2]),
                                                              np.sin(0.5 + scan.angles[:2])]
    np.testing.assert_allclose(np.sort(occupied, axis=0), np.sort(hits, axis=0), atol=1e-12)

    bad = tmp_path / "bad.log"
    write_log(bad, [
        "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1.0 host 1.0",
        "FLASER 3 1.0 nan 3.0 0 0 0 0 0 0 2.0 host 2.0",
        "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 3.0 host 3.0",
    ])
    with pytest.raises(sfgmp.FormatError, match=r"bad\.log:2"):
        sfgmp.read_carmen_log(bad)
    lenient = sfgmp.read_carmen_log(bad, lenient=True)
    assert len(lenient) == 2 and lenient.malformed_lines == 1
    again = sfgmp.read_carmen_log(bad, options=sfgmp.CarmenOptions(lenient=True))
    assert again.malformed_lines == 1


def test_intel_log_if_present():
    path = data_dir() / "intel" / "intel.gfs.log"
    if not path.exists():
        pytest.skip(f"{path} not found (set SFGMP_DATA)")
    log = sfgmp.read_carmen_log(path)
    assert len(log) == 910
    assert all(len(s.ranges) == 180 for s in log.scans[:10])
    np.testing.assert_allclose(np.degrees(log.scans[0].angles[[0, 90, 179]]), [-90, 0, 89],
                               atol=1e-9)


def test_render_occupancy_is_viridis_of_p_per_cell_and_png_round_trips(ring_map, tmp_path):
    import matplotlib
    import matplotlib.image

    options = sfgmp.RenderOptions(pixel_size=0.1)
    picture = sfgmp.render_occupancy(ring_map, ((0.0, 0.0), (6.0, 6.0)), options)
    image = picture.image
    assert image.dtype == np.uint8 and image.shape == (60, 60, 3)  # one pixel per 0.1 m cell
    # Pixel (row j, column i) is viridis(p) at the cell's centre, row 0 at the top.
    i, j = np.meshgrid(np.arange(60), np.arange(60))
    centres = np.c_[0.05 + 0.1 * i.ravel(), 5.95 - 0.1 * j.ravel()]
    p = ring_map.occupancy(centres)
    expected = matplotlib.colormaps["viridis"](p)[:, :3] * 255
    # Our 33-knot table is within 2.5/255 of viridis; matplotlib looks p up in 256 steps.
    assert np.abs(image.reshape(-1, 3).astype(float) - expected).max() <= 4.5
    np.testing.assert_allclose(picture.to_pixels(np.array([[0.05, 5.95]])), [[0.5, 0.5]])
    # A path lands on the pixels the world-to-pixel mapping names.
    picture.draw_polyline(np.array([[0.5, 0.5], [5.5, 5.5]]), colour=(255, 0, 0), width=3)
    col, row = picture.to_pixels(np.array([[3.0, 3.0]]))[0].astype(int)
    np.testing.assert_array_equal(picture.image[row, col], [255, 0, 0])
    picture.draw_marker([0.5, 0.5], "star")
    path = tmp_path / "map.png"
    picture.save_png(path)
    back = (matplotlib.image.imread(path)[:, :, :3] * 255).round().astype(np.uint8)
    np.testing.assert_array_equal(back, picture.image)  # lossless
    sfgmp.write_png(image, tmp_path / "raw.png")
    with pytest.raises(ValueError, match="uint8"):
        sfgmp.write_png(image.astype(float), tmp_path / "bad.png")


def test_data_dir_follows_the_one_rule(monkeypatch, tmp_path):
    assert sfgmp.data_dir(tmp_path / "given") == str(tmp_path / "given")
    monkeypatch.setenv("SFGMP_DATA", str(tmp_path / "env"))
    assert sfgmp.data_dir() == str(tmp_path / "env")
    assert sfgmp.data_dir(tmp_path / "given") == str(tmp_path / "given")
    monkeypatch.setenv("SFGMP_DATA", "")  # empty: as if unset
    default = sfgmp.data_dir()
    assert default.endswith(os.path.join("shared", "datasets"))
    monkeypatch.delenv("SFGMP_DATA")
    assert sfgmp.data_dir() == default
