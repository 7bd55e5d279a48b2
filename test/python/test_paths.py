"""One rule for every input path (io::resolveInput), the same in Python as in the CLI: as given
when it exists, else in the dataset folder (SFGMP_DATA), else in the project's source tree; a
missing file's FileNotFoundError names every place tried."""

import os
import pathlib

import numpy as np
import pytest

import sfgmp

REPO = pathlib.Path(__file__).resolve().parents[2]


def test_project_files_are_found_from_any_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    pairs = sfgmp.read_pairs("datasets/intel_pairs.csv")
    np.testing.assert_array_equal(pairs, sfgmp.read_pairs(str(REPO / "datasets/intel_pairs.csv")))
    assert pairs.shape[1] == 4


def test_the_dataset_folder_is_searched_before_the_source_tree(tmp_path, monkeypatch):
    data = tmp_path / "data"
    (data / "datasets").mkdir(parents=True)
    points = np.array([[0.0, 0.0], [1.0, 1.0]])
    sfgmp.Dataset2D(points, np.array([1, 0])).save(str(data / "mine.csv"))
    sfgmp.write_pairs(np.array([[1.0, 2.0, 3.0, 4.0]]), str(data / "datasets" / "intel_pairs.csv"))
    monkeypatch.setenv("SFGMP_DATA", str(data))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    np.testing.assert_array_equal(sfgmp.load_dataset("mine.csv").points, points)
    np.testing.assert_array_equal(sfgmp.read_pairs("datasets/intel_pairs.csv"), [[1, 2, 3, 4]])


def test_a_missing_file_names_every_place_tried(tmp_path, monkeypatch):
    monkeypatch.setenv("SFGMP_DATA", str(tmp_path / "data"))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(FileNotFoundError) as error:
        sfgmp.load_dataset("nowhere/train.hds")
    message = str(error.value)
    for place in ("nowhere/train.hds", str(tmp_path), str(tmp_path / "data" / "nowhere" / "train.hds"),
                  str(REPO / "nowhere" / "train.hds")):
        assert place in message, (place, message)
    assert error.value.filename == "nowhere/train.hds"
    # An absolute path is only itself.
    with pytest.raises(FileNotFoundError, match="looked for /no/such/file.hmap:"):
        sfgmp.load_map("/no/such/file.hmap")
    assert os.environ["SFGMP_DATA"] == str(tmp_path / "data")
