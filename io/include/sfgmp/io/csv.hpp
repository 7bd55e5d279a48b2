#pragma once
/// \file csv.hpp
/// \brief CSV: the one field splitter every CSV reader of the project uses (datasets, pairs,
/// polylines), and the two small CSV formats of the planning experiments:
///  - pairs: a header naming the columns (any order; start_x, start_y, goal_x, goal_y, and
///    start_z, goal_z for 3D; other columns are ignored), then one start-goal pair per line;
///  - polylines: an optional header line, then one vertex `x,y[,z]` per line (extra columns
///    ignored); lines starting with `#` are comments.
/// Blank lines are skipped; a UTF-8 byte-order mark is tolerated; a bad row throws
/// std::runtime_error "FILE:LINE: what is wrong". Written files are atomic (atomic_file.hpp).

#include "sfgmp/types.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace sfgmp::io {

/// \brief Splits one CSV record at commas into `fields` (reusing its capacity); unquoted fields
/// are trimmed of spaces, tabs and carriage returns, a field may be double-quoted ("" is a
/// literal quote). A trailing comma gives a last empty field. Returns false on an unterminated
/// quote.
bool splitCsv(std::string_view line, std::vector<std::string>& fields);

/// \brief The dimension of a pairs CSV file, from its header: 2 for
/// `start_x,start_y,goal_x,goal_y`, 3 when `start_z` and `goal_z` are present too.
/// Throws std::runtime_error naming the file when it cannot be read or the header lacks a
/// column.
int pairsDimension(const std::string& path);

/// \brief Reads a pairs CSV file (see the file comment). Throws std::runtime_error
/// "FILE:LINE: what is wrong" for a missing column, a wrong number of fields or a non-finite
/// number, and when there are no pairs or they are not D-dimensional.
template <int D>
std::vector<StartGoal<D>> readPairs(const std::string& path);

/// \brief Writes pairs as CSV (the header readPairs wants; each number the shortest text that
/// reads back to the same double) atomically. Throws InvalidArgument on a non-finite coordinate.
template <int D>
void writePairs(const std::vector<StartGoal<D>>& pairs, const std::string& path);

/// \brief Reads a polyline CSV file (see the file comment) of at least two vertices. Throws
/// std::runtime_error "FILE:LINE: what is wrong" for a field that is not a finite number or a
/// row with fewer than D fields, and "FILE: ..." for fewer than two vertices.
template <int D>
PointSet<D> readPolyline(const std::string& path);

/// \brief Writes a polyline as CSV (header `x,y[,z]`, 10 significant digits) atomically.
template <int D>
void writePolyline(const PointSet<D>& path, const std::string& file);

}  // namespace sfgmp::io
