/// \file import.cpp
/// \brief OctoMap trees and scan graphs to labelled 3D points (see import.hpp).

#include "sfgmp/octomap/import.hpp"

#include "sfgmp/io/atomic_file.hpp"
#include "sfgmp/io/binary.hpp"
#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace sfgmp::octomap {
namespace {

constexpr int kTreeDepth = 16;  // OctoMap's fixed maximum depth

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

// --- tree file validation -----------------------------------------------------------------

enum class TreeFormat { Binary, Full };

struct TreeHeader {
  TreeFormat format = TreeFormat::Binary;
  std::string id;
  std::uint64_t size = 0;
  double resolution = 0;
  std::size_t dataOffset = 0;
};

TreeHeader parseTreeHeader(const std::string& bytes, const std::string& path) {
  static const std::string binaryHeader = "# Octomap OcTree binary file";
  static const std::string fullHeader = "# Octomap OcTree file";
  TreeHeader h;
  std::size_t pos = bytes.find('\n');
  if (pos == std::string::npos) fail(path, "not an OctoMap file (no header line)");
  const std::string_view first(bytes.data(), pos);
  if (first.compare(0, binaryHeader.size(), binaryHeader) == 0)
    h.format = TreeFormat::Binary;
  else if (first.compare(0, fullHeader.size(), fullHeader) == 0)
    h.format = TreeFormat::Full;
  else
    fail(path, "not an OctoMap tree: the first line must start with '" + binaryHeader +
                   "' (.bt) or '" + fullHeader +
                   "' (.ot); old headerless .bt files must be converted with "
                   "OctoMap's convert_octree");
  ++pos;
  bool haveSize = false;
  while (true) {
    if (pos >= bytes.size()) fail(path, "truncated OctoMap header (no 'data' line)");
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) fail(path, "truncated OctoMap header (no 'data' line)");
    std::istringstream line(bytes.substr(pos, end - pos));
    pos = end + 1;
    std::string key;
    if (!(line >> key) || key[0] == '#') continue;
    if (key == "data") break;
    if (key == "id") {
      line >> h.id;
    } else if (key == "size") {
      long long n = -1;
      if (!(line >> n) || n < 0) fail(path, "invalid 'size' in the OctoMap header");
      h.size = static_cast<std::uint64_t>(n);
      haveSize = true;
    } else if (key == "res") {
      if (!(line >> h.resolution) || !std::isfinite(h.resolution) || !(h.resolution > 0))
        fail(path, "invalid 'res' in the OctoMap header");
    }
  }
  if (h.id == "1") h.id = "OcTree";  // deprecated id, as OctoMap itself accepts
  if (h.id.empty()) fail(path, "the OctoMap header has no 'id'");
  if (!(h.resolution > 0)) fail(path, "the OctoMap header has no 'res'");
  if (!haveSize) fail(path, "the OctoMap header has no 'size'");
  h.dataOffset = pos;
  return h;
}

// Walks the node stream exactly as OctoMap will read it, with bounds and depth checks.
class TreeWalker {
 public:
  TreeWalker(const std::string& bytes, std::size_t offset, const std::string& path,
             std::size_t dataBytes)
      : reader_(bytes, path), path_(path), dataBytes_(dataBytes) {
    reader_.skip(offset, "OctoMap header");
  }

  std::uint64_t binary() {
    nodes_ = 1;
    binaryNode(0);
    return nodes_;
  }
  std::uint64_t full() {
    nodes_ = 1;
    fullNode(0);
    return nodes_;
  }

 private:
  void binaryNode(int depth) {
    const unsigned bits = reader_.unsignedLE<2>("OctoMap tree node");
    std::array<bool, 8> inner{};
    for (int i = 0; i < 8; ++i) {
      const unsigned pair = (bits >> (2 * i)) & 3u;  // bit 2i: "free", bit 2i+1: "occupied"
      if (pair == 0) continue;
      ++nodes_;
      if (pair == 3) {
        if (depth + 1 >= kTreeDepth)
          fail(path_, "corrupt OctoMap tree: inner node below the maximum depth at byte " +
                          std::to_string(reader_.offset()));
        inner[static_cast<std::size_t>(i)] = true;
      }
    }
    for (int i = 0; i < 8; ++i)
      if (inner[static_cast<std::size_t>(i)]) binaryNode(depth + 1);
  }

  void fullNode(int depth) {
    reader_.need(dataBytes_, "OctoMap tree node data");
    const std::size_t at = reader_.offset();
    const float logOdds = reader_.f32("OctoMap node occupancy");
    if (!std::isfinite(logOdds))
      fail(path_, "corrupt OctoMap tree: non-finite occupancy at byte " + std::to_string(at));
    reader_.skip(dataBytes_ - 4, "OctoMap node data");
    const unsigned children = reader_.u8("OctoMap node children");
    if (children != 0 && depth + 1 > kTreeDepth)
      fail(path_, "corrupt OctoMap tree: node below the maximum depth at byte " +
                      std::to_string(reader_.offset()));
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) {
        ++nodes_;
        fullNode(depth + 1);
      }
  }

  io::ByteReader reader_;
  const std::string& path_;
  std::size_t dataBytes_;
  std::uint64_t nodes_ = 0;
};

// Debian's liboctomap is built with its debug messages on ("Reading binary octree type ...");
// the reads below are validated first, so all it would print is that chatter: keep it off
// stderr while OctoMap reads.
class QuietCerr {
 public:
  QuietCerr() : saved_(std::cerr.rdbuf(nullptr)) {}
  ~QuietCerr() { std::cerr.rdbuf(saved_); }
  QuietCerr(const QuietCerr&) = delete;
  QuietCerr& operator=(const QuietCerr&) = delete;

 private:
  std::streambuf* saved_;
};

// An occupancy tree read and validated from a file; exactly one member is set.
struct LoadedTree {
  std::unique_ptr<::octomap::OcTree> ocTree;
  std::unique_ptr<::octomap::ColorOcTree> colorTree;
  std::string id;
};

LoadedTree loadTree(const std::string& path) {
  const std::string bytes = io::readFile(path);
  const TreeHeader h = parseTreeHeader(bytes, path);
  std::size_t nodeData = 0;
  if (h.format == TreeFormat::Binary) {
    if (h.id != "OcTree" && h.id != "ColorOcTree")
      fail(path, "unsupported tree type '" + h.id + "' in a .bt file");
  } else if (h.id == "OcTree") {
    nodeData = 4;  // float log-odds
  } else if (h.id == "ColorOcTree") {
    nodeData = 4 + 3;  // float log-odds, r g b
  } else {
    fail(path, "unsupported tree type '" + h.id + "' (supported: OcTree, ColorOcTree)");
  }
  if (h.size == 0) {  // an empty tree has no node data at all
    LoadedTree empty;
    empty.ocTree = std::make_unique<::octomap::OcTree>(h.resolution);
    empty.id = h.id;
    return empty;
  }
  std::uint64_t nodes = 0;
  {
    TreeWalker walker(bytes, h.dataOffset, path, nodeData);
    nodes = h.format == TreeFormat::Binary ? walker.binary() : walker.full();
  }
  if (nodes != h.size)
    fail(path, "corrupt OctoMap tree: the header says " + std::to_string(h.size) +
                   " nodes, the data holds " + std::to_string(nodes));
  // An OctoMap node with its share of its parent's child-pointer array and the allocator's
  // overhead; a ColorOcTree node adds its colour.
  checkMemory(static_cast<double>(nodes), 64,
              path + ": octree of " + std::to_string(nodes) + " nodes");

  std::istringstream in(bytes);
  const QuietCerr quiet;
  LoadedTree tree;
  tree.id = h.id;
  if (h.format == TreeFormat::Binary) {
    // A .bt stores occupied/free only; it is read into an OcTree whatever its id says.
    tree.ocTree = std::make_unique<::octomap::OcTree>(h.resolution);
    if (!tree.ocTree->readBinary(in)) fail(path, "OctoMap could not read the tree");
    tree.id = "OcTree";
  } else {
    std::unique_ptr<::octomap::AbstractOcTree> any(::octomap::AbstractOcTree::read(in));
    if (!any) fail(path, "OctoMap could not read the tree");
    if (auto* t = dynamic_cast<::octomap::ColorOcTree*>(any.get())) {
      any.release();
      tree.colorTree.reset(t);
    } else if (auto* t2 = dynamic_cast<::octomap::OcTree*>(any.get())) {
      any.release();
      tree.ocTree.reset(t2);
    } else {
      fail(path, "unsupported tree type '" + h.id + "'");
    }
  }
  return tree;
}

// --- leaves to points ---------------------------------------------------------------------

// Index range [first, last) of voxel centres lo + (j + 0.5) res, j < k, inside [cropLo, cropHi].
void axisRange(double lo, double res, std::int64_t k, double cropLo, double cropHi,
               std::int64_t& first, std::int64_t& last) {
  const double a = std::ceil((cropLo - lo) / res - 0.5);
  const double b = std::floor((cropHi - lo) / res - 0.5) + 1;
  first = static_cast<std::int64_t>(std::clamp(a, 0.0, static_cast<double>(k)));
  last = static_cast<std::int64_t>(std::clamp(b, 0.0, static_cast<double>(k)));
  if (last < first) last = first;
}

// Visits the candidate points of every leaf: visit(label, centre, leafMin, voxel, k, ranges).
template <class Tree, class Visit>
void forEachLeafBlock(const Tree& tree, const OctomapImportOptions& o, Visit&& visit) {
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const int label = tree.isNodeOccupied(*it) ? 1 : 0;
    const double size = it.getSize();
    const auto c = it.getCoordinate();
    const Vec<3> centre(c.x(), c.y(), c.z());
    std::int64_t k = 1;
    double voxel = size;
    if (o.subdividePruned) {
      k = std::max<std::int64_t>(1, std::llround(size / res));
      voxel = size / static_cast<double>(k);
    }
    const Vec<3> lo = centre - Vec<3>::Constant(size / 2);
    std::array<std::int64_t, 3> first{}, last{};
    for (int d = 0; d < 3; ++d) {
      if (o.crop)
        axisRange(lo[d], voxel, k, o.crop->lo[d], o.crop->hi[d], first[static_cast<std::size_t>(d)],
                  last[static_cast<std::size_t>(d)]);
      else
        first[static_cast<std::size_t>(d)] = 0, last[static_cast<std::size_t>(d)] = k;
    }
    visit(label, lo, voxel, first, last);
  }
}

template <class Tree>
LabelledPoints<3> treeToPoints(const Tree& tree, const OctomapImportOptions& o,
                               const std::string& path) {
  // Pass 1: candidate counts per class.
  std::array<std::uint64_t, 2> candidates{0, 0};
  forEachLeafBlock(tree, o,
                   [&](int label, const Vec<3>&, double, const auto& first, const auto& last) {
                     std::uint64_t n = 1;
                     for (int d = 0; d < 3; ++d)
                       n *= static_cast<std::uint64_t>(last[static_cast<std::size_t>(d)] -
                                                       first[static_cast<std::size_t>(d)]);
                     candidates[static_cast<std::size_t>(label)] += n;
                   });
  const std::uint64_t total = candidates[0] + candidates[1];
  if (total > static_cast<std::uint64_t>(o.maxCandidates))
    fail(path, "the tree expands to " + std::to_string(total) +
                   " candidate voxels, more than maxCandidates = " +
                   std::to_string(o.maxCandidates) + " (crop it, or turn off subdividePruned)");

  // Kept per class: round(fraction * candidates), then scaled to maxPoints in total.
  const std::array<double, 2> fraction{o.freeFraction, o.occupiedFraction};
  std::array<std::uint64_t, 2> keep{};
  for (std::size_t c = 0; c < 2; ++c)
    keep[c] = std::min<std::uint64_t>(
        candidates[c],
        static_cast<std::uint64_t>(std::llround(fraction[c] * static_cast<double>(candidates[c]))));
  const std::uint64_t kept = keep[0] + keep[1];
  if (o.maxPoints > 0 && kept > static_cast<std::uint64_t>(o.maxPoints)) {
    const double scale = static_cast<double>(o.maxPoints) / static_cast<double>(kept);
    keep[1] = static_cast<std::uint64_t>(std::llround(static_cast<double>(keep[1]) * scale));
    keep[1] = std::min<std::uint64_t>(keep[1], static_cast<std::uint64_t>(o.maxPoints));
    keep[0] = static_cast<std::uint64_t>(o.maxPoints) - keep[1];
  }

  // Pass 2: selection sampling (Knuth's Algorithm S) per class, in leaf order.
  checkMemory(static_cast<double>(keep[0] + keep[1]), 3 * 8 + 2 * 4,
              path + ": " + std::to_string(keep[0] + keep[1]) +
                  " labelled points (set maxPoints, crop the tree or turn off subdividePruned)");
  LabelledPoints<3> out;
  const auto n = static_cast<Eigen::Index>(keep[0] + keep[1]);
  out.points.resize(n, 3);
  out.labels.resize(n);
  out.scan.setConstant(n, -1);
  Rng rng = Rng::unmixed(o.seed);
  std::array<std::uint64_t, 2> seen{0, 0}, chosen{0, 0};
  Eigen::Index row = 0;
  forEachLeafBlock(
      tree, o, [&](int label, const Vec<3>& lo, double voxel, const auto& first, const auto& last) {
        const auto c = static_cast<std::size_t>(label);
        for (std::int64_t iz = first[2]; iz < last[2]; ++iz)
          for (std::int64_t iy = first[1]; iy < last[1]; ++iy)
            for (std::int64_t ix = first[0]; ix < last[0]; ++ix) {
              const std::uint64_t left = candidates[c] - seen[c];
              const std::uint64_t need = keep[c] - chosen[c];
              ++seen[c];
              if (need == 0) continue;
              const bool take = need == left || rng.uniform() * static_cast<double>(left) <
                                                    static_cast<double>(need);
              if (!take) continue;
              ++chosen[c];
              out.points(row, 0) = lo[0] + (static_cast<double>(ix) + 0.5) * voxel;
              out.points(row, 1) = lo[1] + (static_cast<double>(iy) + 0.5) * voxel;
              out.points(row, 2) = lo[2] + (static_cast<double>(iz) + 0.5) * voxel;
              out.labels[row] = label;
              ++row;
            }
      });
  if (row != n)
    fail(path,
         "internal error: sampled " + std::to_string(row) + " of " + std::to_string(n) + " points");
  return out;
}

template <class Tree>
OctomapInfo treeInfo(const Tree& tree) {
  OctomapInfo info;
  info.resolution = tree.getResolution();
  info.nodes = static_cast<std::int64_t>(tree.size());
  bool any = false;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    (tree.isNodeOccupied(*it) ? info.occupiedLeaves : info.freeLeaves)++;
    const auto c = it.getCoordinate();
    const Vec<3> centre(c.x(), c.y(), c.z());
    const Vec<3> half = Vec<3>::Constant(it.getSize() / 2);
    if (!any) {
      info.bounds.lo = centre - half;
      info.bounds.hi = centre + half;
      any = true;
    } else {
      info.bounds.lo = info.bounds.lo.cwiseMin(centre - half);
      info.bounds.hi = info.bounds.hi.cwiseMax(centre + half);
    }
  }
  return info;
}

void checkFraction(double f, const char* name) {
  if (!(f >= 0 && f <= 1))
    throw InvalidArgument(std::string(name) + " must lie in [0, 1], got " + std::to_string(f));
}

void checkCrop(const std::optional<Box<3>>& crop, const char* owner) {
  if (crop && (!crop->lo.allFinite() || !crop->hi.allFinite() ||
               !(crop->lo.array() <= crop->hi.array()).all()))
    throw InvalidArgument(std::string(owner) + ".crop must be a finite box with lo <= hi");
}

// --- scan graph ---------------------------------------------------------------------------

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

void OctomapImportOptions::validate() const {
  checkFraction(occupiedFraction, "OctomapImportOptions.occupiedFraction");
  checkFraction(freeFraction, "OctomapImportOptions.freeFraction");
  if (maxPoints < 0)
    throw InvalidArgument("OctomapImportOptions.maxPoints must be >= 0, got " +
                          std::to_string(maxPoints));
  if (maxCandidates <= 0)
    throw InvalidArgument("OctomapImportOptions.maxCandidates must be > 0, got " +
                          std::to_string(maxCandidates));
  checkCrop(crop, "OctomapImportOptions");
}

void ScanGraphImportOptions::validate() const {
  if (!(maxRange >= 0) || !std::isfinite(maxRange))
    throw InvalidArgument("ScanGraphImportOptions.maxRange must be >= 0, got " +
                          std::to_string(maxRange));
  if (!(freePerMetre >= 0) || !std::isfinite(freePerMetre))
    throw InvalidArgument("ScanGraphImportOptions.freePerMetre must be >= 0, got " +
                          std::to_string(freePerMetre));
  if (!(freeMargin >= 0) || !std::isfinite(freeMargin))
    throw InvalidArgument("ScanGraphImportOptions.freeMargin must be >= 0, got " +
                          std::to_string(freeMargin));
  checkCrop(crop, "ScanGraphImportOptions");
}

LabelledPoints<3> octomapToPoints(const std::string& path, const OctomapImportOptions& options) {
  options.validate();
  const LoadedTree tree = loadTree(path);
  return tree.ocTree ? treeToPoints(*tree.ocTree, options, path)
                     : treeToPoints(*tree.colorTree, options, path);
}

OctomapInfo octomapInfo(const std::string& path) {
  const LoadedTree tree = loadTree(path);
  OctomapInfo info = tree.ocTree ? treeInfo(*tree.ocTree) : treeInfo(*tree.colorTree);
  info.treeType = tree.id;
  return info;
}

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
