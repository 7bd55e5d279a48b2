#pragma once
/// \file dataset_file.hpp
/// \brief Training datasets on disk: the native binary format (.hds) and CSV.
///
/// Native format, version 2 (all integers and floats little-endian, floats IEEE-754 binary64):
///
/// | offset | size | field |
/// | --- | --- | --- |
/// | 0 | 8 | magic `SFGMPHDS` |
/// | 8 | 4 | u32 format version (2) |
/// | 12 | 4 | u32 dimension D (2 or 3) |
/// | 16 | 8 | u64 number of points N |
/// | 24 | 8 | f64 resolution of the grid the points were sampled on (m; 0: none) |
/// | 32 | 8 N D | f64 coordinates, point by point: x_0 y_0 [z_0] x_1 y_1 ... (m) |
/// | ... | N | i8 labels (1 occupied, 0 free) |
/// | ... | 4 N | i32 scan ids (-1: not from a scan) |
/// | end - 8 | 8 | u64 FNV-1a 64 of every byte before it |
///
/// Version 1 has no resolution field (the coordinates start at offset 24; resolution 0); it is
/// still read. Readers check the magic, version and dimension, that the file is exactly
/// header + N (8 D + 5) + 8 bytes (before allocating anything), the checksum, and that labels are
/// 0/1, coordinates finite and the resolution >= 0.
///
/// CSV: a header line naming the columns, then one row per point. Required columns `x`, `y`
/// (and `z` for 3D data) and `label`; optional `scan`; other columns are ignored; any order;
/// names are case-insensitive. label 1 = occupied, 0 or -1 = free. Blank lines and lines
/// starting with `#` are skipped, except `# resolution: R` before the header, which gives
/// LabelledPoints::resolution (written when it is not 0); fields may be double-quoted. A bad row (missing field,
/// non-number, NaN/inf, bad label) throws std::runtime_error "FILE:LINE: what is wrong".
/// Written CSV has the header `x,y[,z],label,scan` and shortest round-trip numbers.

#include "sfgmp/dataset.hpp"

#include <iosfwd>
#include <string>

namespace sfgmp::io {

/// \brief The two dataset formats.
enum class DatasetFormat { Native, Csv };

/// \brief Native when the file starts with the native magic, CSV when it does not and is text
/// (or is named *.csv); throws std::runtime_error naming the path otherwise or when unreadable.
DatasetFormat detectDatasetFormat(const std::string& path);

/// \brief The dimension (2 or 3) of the dataset at `path` (either format), read from its header.
int datasetDimension(const std::string& path);

/// \brief Loads a dataset of dimension D in either format (detectDatasetFormat); throws
/// std::runtime_error naming the path when it is malformed or has another dimension.
template <int D>
LabelledPoints<D> loadDataset(const std::string& path);

/// \brief Saves `data` atomically: CSV when `path` ends in .csv (any case), else native.
/// Throws InvalidArgument when `data` is inconsistent, std::runtime_error on I/O failure.
template <int D>
void saveDataset(const LabelledPoints<D>& data, const std::string& path);

/// \brief Saves `data` in the native format atomically.
template <int D>
void saveDatasetNative(const LabelledPoints<D>& data, const std::string& path);

/// \brief Loads a native-format file.
template <int D>
LabelledPoints<D> loadDatasetNative(const std::string& path);

/// \brief Saves `data` as CSV atomically.
template <int D>
void saveDatasetCsv(const LabelledPoints<D>& data, const std::string& path);

/// \brief Loads a CSV file.
template <int D>
LabelledPoints<D> loadDatasetCsv(const std::string& path);

/// \brief Parses CSV from `in`; `name` stands for the file in messages.
template <int D>
LabelledPoints<D> readDatasetCsv(std::istream& in, const std::string& name);

/// \brief Writes `data` as CSV to `out`.
template <int D>
void writeDatasetCsv(const LabelledPoints<D>& data, std::ostream& out);

}  // namespace sfgmp::io
