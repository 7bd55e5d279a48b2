/// \file dataset.cpp
/// \brief Labelled points, laser scans to labelled points, and the block hold-out split.

#include "sfgmp/dataset.hpp"

#include "sfgmp/memory_budget.hpp"
#include "sfgmp/random.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>
#include <vector>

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
  if (n == 0) resolution = other.resolution;
  else if (other.size() > 0 && other.resolution != resolution) resolution = 0;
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
  out.resolution = resolution;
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
  if (!(resolution >= 0) || !std::isfinite(resolution))
    throw InvalidArgument(std::string(what) + ": resolution " + std::to_string(resolution) +
                          " is not a finite number >= 0");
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

ScanSamplingOptions ScanSamplingOptions::surfaceBandFor(double gamma, double cutoff) const {
  if (!(gamma > 0) || !std::isfinite(gamma))
    throw InvalidArgument("ScanSamplingOptions::surfaceBandFor: gamma must be > 0, got " +
                          std::to_string(gamma));
  if (!(cutoff > 0 && cutoff < 1))
    throw InvalidArgument("ScanSamplingOptions::surfaceBandFor: cutoff must be in (0, 1), got " +
                          std::to_string(cutoff));
  ScanSamplingOptions o = *this;
  o.surfaceFreeSpacing = 0.5 * std::sqrt(M_PI / gamma);
  o.surfaceFreeDepth = std::sqrt(std::log(1.0 / cutoff) / gamma);
  return o;
}

LabelledPoints<2> scansToPoints(const std::vector<LaserScan>& scans,
                                const ScanSamplingOptions& options) {
  options.validate();

  // Counted in floating point: an absurd range or density must reach the memory check below,
  // not overflow an integer.
  auto freeCountOf = [&](double d) { return std::max(1.0, std::floor(d * options.freePerMetre)); };
  auto freeCount = [&](double d) { return static_cast<long>(freeCountOf(d)); };
  // The surface band of a return at d: its length, and the number of strata of length
  // surfaceFreeSpacing that cover it (the last one possibly in part).
  auto bandOf = [&](double d) {
    return std::min(options.surfaceFreeDepth, std::max(0.0, d - options.freeMargin));
  };
  auto bandCountOf = [&](double d) { return std::ceil(bandOf(d) / options.surfaceFreeSpacing); };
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
        total += 1 + freeCountOf(d) + bandCountOf(d);
      }
    }
  }
  checkMemory(total, 2 * 8.0 + 2 * 4.0,
              "scansToPoints: labelled points of " + std::to_string(scans.size()) +
                  " scans (freePerMetre = " + std::to_string(options.freePerMetre) +
                  " per m, rangeLimit = " + std::to_string(options.rangeLimit) + " m)");

  // The sine of the angle between beam b and the surface it hit, the surface's direction
  // estimated from the hits of the neighbouring beams b - 1 and b + 1 (returns within
  // rangeLimit): the larger of the two one-sided estimates (at the edge of an object one
  // neighbour lies on another surface, which makes its estimate small); 1 when neither
  // neighbour is a return (nothing to tell the direction).
  auto isReturn = [&](const LaserScan& scan, size_t b) {
    const double d = scan.ranges[b];
    return d > 0 && d < scan.maxRange && d <= options.rangeLimit;
  };
  auto hit = [](const LaserScan& scan, size_t b) {
    const double a = scan.theta + scan.angles[b];
    return Vec<2>(scan.x + scan.ranges[b] * std::cos(a), scan.y + scan.ranges[b] * std::sin(a));
  };
  auto sinIncidence = [&](const LaserScan& scan, size_t b, double ux, double uy) {
    const Vec<2> h = hit(scan, b);
    double best = -1;
    for (const long side : {-1L, 1L}) {
      const long nb = static_cast<long>(b) + side;
      if (nb < 0 || nb >= static_cast<long>(scan.ranges.size()) ||
          !isReturn(scan, static_cast<size_t>(nb)))
        continue;
      const Vec<2> t = hit(scan, static_cast<size_t>(nb)) - h;
      const double len = t.norm();
      if (!(len > 0)) continue;
      best = std::max(best, std::abs(ux * t.y() - uy * t.x()) / len);
    }
    return best < 0 ? 1.0 : best;
  };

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
      if (noReturn) continue;
      // Surface band, stratified: one free point per stratum of length w along the beam,
      // stratum j covering (reach - (j + 1) w, reach - j w], cut at the band's end; a point
      // drawn uniformly in a whole stratum is kept when it falls inside the band, so a partial
      // stratum gets a point with the probability of its share. w = surfaceFreeSpacing / sin a,
      // a the angle between beam and surface: one point per surfaceFreeSpacing of depth
      // *across* the surface, whatever the incidence.
      const double sinA = options.surfaceFreeIncidence ? sinIncidence(scan, b, ux, uy) : 1.0;
      if (!(sinA > 1e-9)) continue;
      const double band = bandOf(d), w = options.surfaceFreeSpacing / sinA;
      const auto nBand = static_cast<long>(std::ceil(band / w));
      for (long j = 0; j < nBand; ++j) {
        const double depth = (static_cast<double>(j) + rng.uniform()) * w;
        if (depth > band) continue;
        const double r = reach - depth;
        out.points(k, 0) = scan.x + r * ux;
        out.points(k, 1) = scan.y + r * uy;
        out.labels[k] = 0;
        out.scan[k] = static_cast<int>(s);
        ++k;
      }
    }
  }
  out.resize(k);  // the surface bands' partial strata were counted as whole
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

template <int D>
void splitEveryKth(const LabelledPoints<D>& all, int every, std::uint64_t seed,
                   LabelledPoints<D>& train, LabelledPoints<D>& test) {
  if (every <= 0)
    throw InvalidArgument("splitEveryKth: the hold-out period must be > 0, got " +
                          std::to_string(every));
  const auto n = static_cast<std::size_t>(all.size());
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  Rng rng(seed);
  shuffle(order.begin(), order.end(), rng);
  std::vector<bool> held(n, false);
  const auto k = static_cast<std::size_t>(every);
  for (std::size_t i = k - 1; i < n; i += k) held[order[i]] = true;
  test = all.select(held);
  held.flip();
  train = all.select(held);
}

template <int D>
double observedMeasure(const PointSet<D>& points, double cell) {
  if (!(cell > 0) || !std::isfinite(cell))
    throw InvalidArgument("observedMeasure: cell size must be > 0, got " + std::to_string(cell));
  // Cells keyed by their integer coordinates (64 bits per axis, hashed into one key).
  std::unordered_set<std::uint64_t> cells;
  cells.reserve(static_cast<std::size_t>(points.rows() / 4 + 16));
  std::unordered_set<std::string> overflow;  // only for coordinates beyond 2^20 cells
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    std::uint64_t key = 0;
    bool small = true;
    for (int d = 0; d < D; ++d) {
      const double c = std::floor(points(i, d) / cell);
      if (!(std::abs(c) < 1048576.0)) {
        small = false;
        break;
      }
      key |= static_cast<std::uint64_t>(static_cast<std::int64_t>(c) + 1048576) << (21 * d);
    }
    if (small) {
      cells.insert(key);
    } else {
      std::string k;
      for (int d = 0; d < D; ++d) k += std::to_string(std::floor(points(i, d) / cell)) + ",";
      overflow.insert(k);
    }
  }
  return static_cast<double>(cells.size() + overflow.size()) * std::pow(cell, D);
}

template struct LabelledPoints<2>;
template struct LabelledPoints<3>;
template void splitByScanBlocks<2>(const LabelledPoints<2>&, int, int, LabelledPoints<2>&,
                                   LabelledPoints<2>&);
template void splitByScanBlocks<3>(const LabelledPoints<3>&, int, int, LabelledPoints<3>&,
                                   LabelledPoints<3>&);
template void splitEveryKth<2>(const LabelledPoints<2>&, int, std::uint64_t, LabelledPoints<2>&,
                               LabelledPoints<2>&);
template void splitEveryKth<3>(const LabelledPoints<3>&, int, std::uint64_t, LabelledPoints<3>&,
                               LabelledPoints<3>&);
template double observedMeasure<2>(const PointSet<2>&, double);
template double observedMeasure<3>(const PointSet<3>&, double);

}  // namespace sfgmp
