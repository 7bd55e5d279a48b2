/// \file dataset.cpp
/// \brief Labelled points, laser scans to labelled points, and the block hold-out split.

#include "sfgmp/dataset.hpp"

#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sfgmp {

template <int D>
void LabelledPoints<D>::resize(Eigen::Index n) {
  points.conservativeResize(n, Eigen::NoChange);
  labels.conservativeResize(n);
  scan.conservativeResize(n);
}

template <int D>
void LabelledPoints<D>::append(const LabelledPoints& other) {
  const Eigen::Index n = size();
  resize(n + other.size());
  points.bottomRows(other.size()) = other.points;
  labels.tail(other.size()) = other.labels;
  scan.tail(other.size()) = other.scan;
}

template <int D>
LabelledPoints<D> LabelledPoints<D>::select(const std::vector<bool>& mask) const {
  if (static_cast<Eigen::Index>(mask.size()) != size())
    throw InvalidArgument("LabelledPoints::select: mask has " + std::to_string(mask.size()) +
                          " entries for " + std::to_string(size()) + " points");
  const auto kept = static_cast<Eigen::Index>(std::count(mask.begin(), mask.end(), true));
  LabelledPoints out;
  out.resize(kept);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < size(); ++i) {
    if (!mask[static_cast<size_t>(i)]) continue;
    out.points.row(k) = points.row(i);
    out.labels[k] = labels[i];
    out.scan[k] = scan[i];
    ++k;
  }
  return out;
}

template <int D>
void LabelledPoints<D>::validate(const char* what) const {
  if (labels.size() != points.rows() || scan.size() != points.rows())
    throw InvalidArgument(std::string(what) + ": " + std::to_string(points.rows()) + " points, " +
                          std::to_string(labels.size()) + " labels, " +
                          std::to_string(scan.size()) + " scan ids");
  for (Eigen::Index i = 0; i < size(); ++i) {
    if (!points.row(i).allFinite())
      throw InvalidArgument(std::string(what) + ": point " + std::to_string(i) +
                            " has a non-finite coordinate");
    if (labels[i] != 0 && labels[i] != 1)
      throw InvalidArgument(std::string(what) + ": point " + std::to_string(i) + " has label " +
                            std::to_string(labels[i]) + " (expected 0 or 1)");
  }
}

template <int D>
Box<D> LabelledPoints<D>::bounds() const {
  if (size() == 0) throw InvalidArgument("LabelledPoints::bounds: no points");
  Box<D> b;
  b.lo = points.colwise().minCoeff().transpose();
  b.hi = points.colwise().maxCoeff().transpose();
  return b;
}

LabelledPoints<2> scansToPoints(const std::vector<LaserScan>& scans,
                                const ScanSamplingOptions& options) {
  options.validate();

  // Counted in floating point: an absurd range or density must reach the memory check below,
  // not overflow an integer.
  auto freeCountOf = [&](double d) { return std::max(1.0, std::floor(d * options.freePerMetre)); };
  auto freeCount = [&](double d) { return static_cast<long>(freeCountOf(d)); };
  // Count first so that the output is allocated once.
  double total = 0;
  for (size_t s = 0; s < scans.size(); ++s) {
    const LaserScan& scan = scans[s];
    if (scan.angles.size() != scan.ranges.size())
      throw InvalidArgument("scansToPoints: scan " + std::to_string(s) + " has " +
                            std::to_string(scan.angles.size()) + " angles but " +
                            std::to_string(scan.ranges.size()) + " ranges");
    if (!std::isfinite(scan.x) || !std::isfinite(scan.y) || !std::isfinite(scan.theta))
      throw InvalidArgument("scansToPoints: scan " + std::to_string(s) + " has a non-finite pose");
    for (size_t b = 0; b < scan.ranges.size(); ++b) {
      const double d = scan.ranges[b];
      if (!std::isfinite(d) || !std::isfinite(scan.angles[b]))
        throw InvalidArgument("scansToPoints: scan " + std::to_string(s) + " beam " +
                              std::to_string(b) + " is not finite");
      if (d <= 0) continue;
      if (d >= scan.maxRange) {
        if (options.noReturnCutoff > 0) total += freeCountOf(options.noReturnCutoff);
      } else if (d <= options.rangeLimit) {
        total += 1 + freeCountOf(d);
      }
    }
  }
  checkMemory(total, 2 * 8.0 + 2 * 4.0,
              "scansToPoints: labelled points of " + std::to_string(scans.size()) +
                  " scans (freePerMetre = " + std::to_string(options.freePerMetre) +
                  " per m, rangeLimit = " + std::to_string(options.rangeLimit) + " m)");

  LabelledPoints<2> out;
  out.resize(static_cast<Eigen::Index>(total));
  Eigen::Index k = 0;
  for (size_t s = 0; s < scans.size(); ++s) {
    const LaserScan& scan = scans[s];
    Rng rng(options.seed ^ mixSeed(static_cast<std::uint64_t>(s)));  // per scan: order-free
    for (size_t b = 0; b < scan.ranges.size(); ++b) {
      const double d = scan.ranges[b];
      if (d <= 0) continue;
      const bool noReturn = d >= scan.maxRange;
      if (!noReturn && d > options.rangeLimit) continue;
      if (noReturn && options.noReturnCutoff <= 0) continue;
      const double a = scan.theta + scan.angles[b];
      const double ux = std::cos(a), uy = std::sin(a);
      const double freeLength = noReturn ? options.noReturnCutoff : d;
      if (!noReturn) {
        out.points(k, 0) = scan.x + d * ux;
        out.points(k, 1) = scan.y + d * uy;
        out.labels[k] = 1;
        out.scan[k] = static_cast<int>(s);
        ++k;
      }
      const double reach = std::max(0.0, freeLength - (noReturn ? 0.0 : options.freeMargin));
      const long nFree = freeCount(freeLength);
      for (long f = 0; f < nFree; ++f) {
        const double r = rng.uniform() * reach;
        out.points(k, 0) = scan.x + r * ux;
        out.points(k, 1) = scan.y + r * uy;
        out.labels[k] = 0;
        out.scan[k] = static_cast<int>(s);
        ++k;
      }
    }
  }
  return out;
}

bool isHeldOut(int scan, int blockSize, int every) {
  if (blockSize <= 0 || every <= 0)
    throw InvalidArgument("isHeldOut: block size and hold-out period must be > 0 (got " +
                          std::to_string(blockSize) + ", " + std::to_string(every) + ")");
  if (scan < 0) return false;
  return (scan / blockSize) % every == every - 1;
}

template <int D>
void splitByScanBlocks(const LabelledPoints<D>& all, int blockSize, int every,
                       LabelledPoints<D>& train, LabelledPoints<D>& test) {
  std::vector<bool> held(static_cast<size_t>(all.size()));
  for (Eigen::Index i = 0; i < all.size(); ++i)
    held[static_cast<size_t>(i)] = isHeldOut(all.scan[i], blockSize, every);
  test = all.select(held);
  held.flip();
  train = all.select(held);
}

template struct LabelledPoints<2>;
template struct LabelledPoints<3>;
template void splitByScanBlocks<2>(const LabelledPoints<2>&, int, int, LabelledPoints<2>&,
                                   LabelledPoints<2>&);
template void splitByScanBlocks<3>(const LabelledPoints<3>&, int, int, LabelledPoints<3>&,
                                   LabelledPoints<3>&);

}  // namespace sfgmp
