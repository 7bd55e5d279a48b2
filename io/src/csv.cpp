/// \file csv.cpp
/// \brief The CSV splitter, pairs and polylines (see csv.hpp).

#include "sfgmp/io/csv.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/text.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace sfgmp::io {

bool splitCsv(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false, wasQuoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"' && trim(field).empty()) {
      quoted = wasQuoted = true;
      field.clear();
    } else if (c == ',') {
      fields.push_back(wasQuoted ? field : std::string(trim(field)));
      field.clear();
      wasQuoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) return false;
  fields.push_back(wasQuoted ? field : std::string(trim(field)));
  return true;
}

namespace {

// The fields of one record; an unterminated quote is an error at `where`.
std::vector<std::string> fieldsOf(std::string_view line, const std::string& where) {
  std::vector<std::string> fields;
  if (!splitCsv(line, fields)) throw std::runtime_error(where + ": unterminated quote");
  return fields;
}

// --- pairs -----------------------------------------------------------------------------------

/// Column indices of the coordinates, from the header; -1 when absent.
struct PairColumns {
  int start[3] = {-1, -1, -1};
  int goal[3] = {-1, -1, -1};
  std::size_t count = 0;
};

PairColumns parseHeader(const std::string& header, const std::string& path) {
  PairColumns c;
  const auto names = fieldsOf(header, path + ":1");
  c.count = names.size();
  const char* axes = "xyz";
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (names[i] == std::string("start_") + axes[a]) c.start[a] = static_cast<int>(i);
      if (names[i] == std::string("goal_") + axes[a]) c.goal[a] = static_cast<int>(i);
    }
  }
  for (int a = 0; a < 2; ++a) {
    if (c.start[a] < 0 || c.goal[a] < 0)
      throw std::runtime_error(path + ":1: the header needs start_x,start_y,goal_x,goal_y (got '" +
                               std::string(trim(header)) + "')");
  }
  if ((c.start[2] < 0) != (c.goal[2] < 0))
    throw std::runtime_error(path + ":1: the header has only one of start_z, goal_z");
  return c;
}

std::string readHeader(std::ifstream& in, const std::string& path) {
  std::string header;
  if (!in || !std::getline(in, header))
    throw std::runtime_error(path + ": cannot read a pairs file (missing or empty)");
  // Tolerate a UTF-8 byte-order mark.
  if (header.size() >= 3 && header.compare(0, 3, "\xEF\xBB\xBF") == 0) header.erase(0, 3);
  return header;
}

double parseNumber(const std::string& text, const std::string& where, const char* column) {
  double v;
  if (!parseFinite(text, v))
    throw std::runtime_error(where + ": " + column + " '" + text + "' is not a finite number");
  return v;
}

}  // namespace

int pairsDimension(const std::string& path) {
  std::ifstream in(path);
  const PairColumns c = parseHeader(readHeader(in, path), path);
  return c.start[2] >= 0 ? 3 : 2;
}

template <int D>
std::vector<StartGoal<D>> readPairs(const std::string& path) {
  std::ifstream in(path);
  const PairColumns c = parseHeader(readHeader(in, path), path);
  const int dim = c.start[2] >= 0 ? 3 : 2;
  if (dim != D)
    throw std::runtime_error(path + ":1: the pairs are " + std::to_string(dim) +
                             "D but a " + std::to_string(D) + "D map is used");
  std::vector<StartGoal<D>> pairs;
  std::string line;
  long lineNo = 1;
  static const char* startNames[3] = {"start_x", "start_y", "start_z"};
  static const char* goalNames[3] = {"goal_x", "goal_y", "goal_z"};
  while (std::getline(in, line)) {
    ++lineNo;
    if (trim(line).empty()) continue;
    const std::string where = path + ":" + std::to_string(lineNo);
    const auto fields = fieldsOf(line, where);
    if (fields.size() != c.count)
      throw std::runtime_error(where + ": " + std::to_string(fields.size()) +
                               " fields, the header has " + std::to_string(c.count));
    StartGoal<D> p;
    for (int a = 0; a < D; ++a) {
      p.start[a] = parseNumber(fields[static_cast<std::size_t>(c.start[a])], where, startNames[a]);
      p.goal[a] = parseNumber(fields[static_cast<std::size_t>(c.goal[a])], where, goalNames[a]);
    }
    pairs.push_back(p);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (pairs.empty()) throw std::runtime_error(path + ": no pairs after the header");
  return pairs;
}

template <int D>
void writePairs(const std::vector<StartGoal<D>>& pairs, const std::string& path) {
  std::string text = D == 3 ? "start_x,start_y,start_z,goal_x,goal_y,goal_z\n"
                            : "start_x,start_y,goal_x,goal_y\n";
  for (const auto& p : pairs) {
    for (int half = 0; half < 2; ++half) {
      const Vec<D>& v = half == 0 ? p.start : p.goal;
      for (int a = 0; a < D; ++a) {
        if (!std::isfinite(v[a])) throw InvalidArgument("writePairs: a coordinate is not finite");
        appendShortest(text, v[a]);
        text += (half == 1 && a == D - 1) ? "\n" : ",";
      }
    }
  }
  writeFileAtomic(path, text);
}

// --- polylines -------------------------------------------------------------------------------

template <int D>
PointSet<D> readPolyline(const std::string& path) {
  std::istringstream in(readFile(path, std::size_t(1) << 28));
  std::vector<Vec<D>> rows;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (lineNo == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    if (rows.empty() && line.find_first_of("xyzXYZ") != std::string::npos) continue;  // header
    const std::string where = path + ":" + std::to_string(lineNo);
    const auto fields = fieldsOf(line, where);
    if (static_cast<int>(fields.size()) < D)
      throw std::runtime_error(where + ": expected " + std::to_string(D) + " coordinates, got " +
                               std::to_string(fields.size()));
    Vec<D> p;
    for (int i = 0; i < D; ++i)
      if (!parseFinite(fields[static_cast<std::size_t>(i)], p[i]))
        throw std::runtime_error(where + ": '" + fields[static_cast<std::size_t>(i)] +
                                 "' is not a finite number");
    rows.push_back(p);
  }
  if (rows.size() < 2)
    throw std::runtime_error(path + ": an initial path needs at least 2 vertices, got " +
                             std::to_string(rows.size()));
  PointSet<D> out(static_cast<Eigen::Index>(rows.size()), D);
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return out;
}

template <int D>
void writePolyline(const PointSet<D>& path, const std::string& file) {
  writeFileAtomic(file, [&](std::ostream& out) {
    out << (D == 2 ? "x,y\n" : "x,y,z\n") << std::setprecision(10);
    for (Eigen::Index i = 0; i < path.rows(); ++i) {
      for (int k = 0; k < D; ++k) out << (k ? "," : "") << path(i, k);
      out << "\n";
    }
  });
}

#define SFGMP_INSTANTIATE(D)                                                             \
  template std::vector<StartGoal<D>> readPairs<D>(const std::string&);                   \
  template void writePairs<D>(const std::vector<StartGoal<D>>&, const std::string&);     \
  template PointSet<D> readPolyline<D>(const std::string&);                              \
  template void writePolyline<D>(const PointSet<D>&, const std::string&);
SFGMP_INSTANTIATE(2)
SFGMP_INSTANTIATE(3)
#undef SFGMP_INSTANTIATE

}  // namespace sfgmp::io
