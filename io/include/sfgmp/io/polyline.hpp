#pragma once
/// \file polyline.hpp
/// \brief Polylines as CSV files: an initial path for the planners (`sfgmp plan --init FILE`),
/// a planned path (`sfgmp plan -o FILE`).
///
/// An optional header line (the first line that is not blank or a `#` comment, when it names
/// columns: it holds one of the letters x, y, z), then one vertex per line: exactly D finite
/// numbers separated by commas. Blank lines and lines starting with `#` are skipped. A malformed
/// line throws std::runtime_error "FILE:LINE: what is wrong". Written files have the header
/// `x,y[,z]` and shortest round-trip numbers.

#include "sfgmp/types.hpp"

#include <iosfwd>
#include <string>

namespace sfgmp::io {

/// \brief Reads a polyline of at least two vertices (N x D) from the file at `path`.
template <int D>
PointSet<D> readPolyline(const std::string& path);

/// \brief Reads a polyline from `in`; `name` stands for the file in messages.
template <int D>
PointSet<D> readPolyline(std::istream& in, const std::string& name);

/// \brief Writes `path` (N x D) to `file` atomically.
template <int D>
void writePolyline(const PointSet<D>& path, const std::string& file);

/// \brief Writes `path` (N x D) as CSV to `out`.
template <int D>
void writePolyline(const PointSet<D>& path, std::ostream& out);

}  // namespace sfgmp::io
