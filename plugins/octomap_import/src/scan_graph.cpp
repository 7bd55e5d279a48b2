/// \file scan_graph.cpp
/// \brief OctoMap binary scan graphs to labelled 3D points (see import.hpp).

#include "import_detail.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/binary.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/octomap/import.hpp"
#include "sfgmp/random.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sfgmp::octomap {
namespace {

using detail::fail;

// OctoMap's Vector3 / Quaternion binary form: an int32 element count, then doubles.
void readVector(io::ByteReader& r, double* out, int n, const char* what) {
  const std::size_t at = r.offset();
  const std::int32_t count = r.i32(what);
  if (count != n)
    r.fail(std::string("corrupt scan graph: ") + what + " at offset " + std::to_string(at) +
           " has " + std::to_string(count) + " elements, expected " + std::to_string(n));
  for (int i = 0; i < n; ++i) out[i] = r.finite(what);
}

}  // namespace

LabelledPoints<3> scanGraphToPoints(const std::string& path,
                                    const ScanGraphImportOptions& options) {
  options.validate();
  const std::string bytes = io::readFile(path);
  io::ByteReader r(bytes, path);
  constexpr std::size_t kPointBytes = 4 + 3 * 8;
  constexpr std::size_t kPoseBytes = (4 + 3 * 8) + (4 + 4 * 8);
  constexpr std::size_t kNodeMinBytes = 4 + kPoseBytes + 4;
  constexpr std::size_t kEdgeBytes = 4 + 4 + kPoseBytes + 8;

  const std::uint32_t nodes = r.u32("node count");
  if (nodes > r.remaining() / kNodeMinBytes)
    fail(path, "corrupt or truncated scan graph: " + std::to_string(nodes) +
                   " nodes cannot fit in " + std::to_string(bytes.size()) + " bytes");

  std::vector<double> coords;
  std::vector<int> labels, scans;
  Rng rng = Rng::unmixed(options.seed);
  double nextCheck = 1 << 16;  // point count at which the memory is checked next
  auto emit = [&](const Vec<3>& p, int label, int scan) {
    if (options.crop && !options.crop->contains(p)) return;
    coords.insert(coords.end(), {p[0], p[1], p[2]});
    labels.push_back(label);
    scans.push_back(scan);
  };
  for (std::uint32_t s = 0; s < nodes; ++s) {
    const std::uint32_t count = r.u32("point count");
    if (count > r.remaining() / kPointBytes)
      fail(path, "corrupt or truncated scan graph: scan " + std::to_string(s) + " claims " +
                     std::to_string(count) + " points, more than the file holds");
    const std::size_t pointsAt = r.offset();
    r.skip(static_cast<std::size_t>(count) * kPointBytes, "scan points");
    double t[3], q[4];
    readVector(r, t, 3, "pose translation");
    readVector(r, q, 4, "pose rotation");
    r.u32("node id");
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(norm > 1e-9))
      fail(path,
           "corrupt scan graph: scan " + std::to_string(s) + " has a zero rotation quaternion");
    const Eigen::Matrix3d rot =
        Eigen::Quaterniond(q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm).toRotationMatrix();
    const Vec<3> origin(t[0], t[1], t[2]);

    io::ByteReader pr(bytes, path);
    pr.skip(pointsAt, "scan graph");
    for (std::uint32_t i = 0; i < count; ++i) {
      double local[3];
      readVector(pr, local, 3, "scan point");
      const Vec<3> ray = rot * Vec<3>(local[0], local[1], local[2]);
      const double d = ray.norm();
      if (!std::isfinite(d))
        fail(path, "corrupt scan graph: point " + std::to_string(i) + " of scan " +
                       std::to_string(s) + " is at an infinite distance");
      if (options.maxRange > 0 && d > options.maxRange) continue;
      emit(origin + ray, 1, static_cast<int>(s));
      if (!(d > 0)) continue;
      const double reach = d - options.freeMargin;
      if (!(reach > 0)) continue;
      // Counted in floating point so that an absurd density reaches the memory check.
      const double nFreeD = std::max(1.0, std::floor(d * options.freePerMetre));
      // Coordinates, label and scan id in the vectors, then in the dataset: checked when the
      // count doubles.
      const double pointsAfter = static_cast<double>(labels.size()) + 1 + nFreeD;
      if (pointsAfter >= nextCheck) {
        checkMemory(2 * pointsAfter, 2 * (3 * 8 + 2 * 4),
                    path + ": labelled points up to scan " + std::to_string(s) +
                        " (freePerMetre = " + std::to_string(options.freePerMetre) + " per m)");
        nextCheck = 2 * pointsAfter;
      }
      const auto nFree = static_cast<std::int64_t>(nFreeD);
      for (std::int64_t k = 0; k < nFree; ++k)
        emit(origin + ray * (rng.uniform() * reach / d), 0, static_cast<int>(s));
    }
  }
  const std::uint32_t edges = r.u32("edge count");
  const std::size_t left = r.remaining();
  if (left != static_cast<std::size_t>(edges) * kEdgeBytes)
    fail(path, "corrupt or truncated scan graph: " + std::to_string(edges) + " edges need " +
                   std::to_string(static_cast<std::size_t>(edges) * kEdgeBytes) + " bytes, " +
                   std::to_string(left) + " are left");

  LabelledPoints<3> out;
  const auto n = static_cast<Eigen::Index>(labels.size());
  out.points.resize(n, 3);
  out.labels.resize(n);
  out.scan.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) out.points(i, d) = coords[static_cast<std::size_t>(3 * i + d)];
    out.labels[i] = labels[static_cast<std::size_t>(i)];
    out.scan[i] = scans[static_cast<std::size_t>(i)];
  }
  return out;
}

}  // namespace sfgmp::octomap
