/// \file polyline.cpp
/// \brief Polyline CSV files (see polyline.hpp).

#include "sfgmp/io/polyline.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "text.hpp"

#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace sfgmp::io {

template <int D>
PointSet<D> readPolyline(std::istream& in, const std::string& name) {
  std::vector<double> coords;
  std::string line;
  long lineNo = 0;
  bool headerAllowed = true;
  while (std::getline(in, line)) {
    ++lineNo;
    const std::string_view text = detail::trim(line);
    if (text.empty() || text.front() == '#') continue;
    if (headerAllowed && text.find_first_of("xyzXYZ") != std::string_view::npos) {
      headerAllowed = false;
      continue;
    }
    headerAllowed = false;
    const std::string where = name + ":" + std::to_string(lineNo) + ": ";
    int fields = 0;
    for (std::size_t start = 0;;) {
      const std::size_t comma = text.find(',', start);
      const std::string_view field =
          detail::trim(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
      double v;
      if (!detail::parseFinite(field, v))
        throw std::runtime_error(where + detail::quoteToken(field) + " is not a finite number");
      if (++fields <= D) coords.push_back(v);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (fields != D)
      throw std::runtime_error(where + "expected " + std::to_string(D) + " coordinates, got " +
                               std::to_string(fields));
  }
  if (in.bad()) throw std::runtime_error(name + ": read error after line " + std::to_string(lineNo));
  const auto n = static_cast<Eigen::Index>(coords.size() / D);
  if (n < 2)
    throw std::runtime_error(name + ": a polyline needs at least 2 vertices, got " +
                             std::to_string(n));
  PointSet<D> out(n, D);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int d = 0; d < D; ++d) out(i, d) = coords[static_cast<std::size_t>(i * D + d)];
  return out;
}

template <int D>
PointSet<D> readPolyline(const std::string& path) {
  std::istringstream in(readFile(path, std::size_t(1) << 28));
  return readPolyline<D>(in, path);
}

template <int D>
void writePolyline(const PointSet<D>& path, std::ostream& out) {
  std::string text = D == 2 ? "x,y\n" : "x,y,z\n";
  for (Eigen::Index i = 0; i < path.rows(); ++i) {
    for (int d = 0; d < D; ++d) {
      if (d) text += ',';
      detail::appendShortest(text, path(i, d));
    }
    text += '\n';
  }
  out << text;
}

template <int D>
void writePolyline(const PointSet<D>& path, const std::string& file) {
  if (!path.allFinite()) throw InvalidArgument("writePolyline: a vertex is not finite");
  writeFileAtomic(file, [&](std::ostream& out) { writePolyline<D>(path, out); });
}

#define SFGMP_INSTANTIATE(D)                                                     \
  template PointSet<D> readPolyline<D>(const std::string&);                      \
  template PointSet<D> readPolyline<D>(std::istream&, const std::string&);       \
  template void writePolyline<D>(const PointSet<D>&, const std::string&);        \
  template void writePolyline<D>(const PointSet<D>&, std::ostream&);
SFGMP_INSTANTIATE(2)
SFGMP_INSTANTIATE(3)
#undef SFGMP_INSTANTIATE

}  // namespace sfgmp::io
