/// \file scan_likelihood.cpp
/// \brief ScanLikelihoodModel: likelihood field and free-space evidence on an occupancy field.

#include "sfgmp/scan_likelihood.hpp"

#include "sfgmp/memory_budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sfgmp {
namespace {

constexpr float kUnset = std::numeric_limits<float>::quiet_NaN();

}  // namespace

// A lattice of both terms over the field's bounds; NaN marks a node not computed yet. Racing
// threads that fill the same node compute and store the same values.
struct ScanLikelihoodModel::Cache {
  Vec<2> lo;
  double step = 0, inverseStep = 0;
  int nx = 0, ny = 0;
  std::unique_ptr<std::atomic<float>[]> hit, free;

  void reset() {
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    for (std::size_t k = 0; k < n; ++k) {
      hit[k].store(kUnset, std::memory_order_relaxed);
      free[k].store(kUnset, std::memory_order_relaxed);
    }
  }
};

ScanLikelihoodModel::ScanLikelihoodModel(const OccupancyField<2>& field,
                                         const ScanLikelihoodOptions& options)
    : field_(field), options_(options) {
  options_.validate();
  logitOccupied_ = std::log(options_.occupiedThreshold / (1 - options_.occupiedThreshold));
  if (options_.cache) {
    const double step =
        options_.cacheResolution > 0 ? options_.cacheResolution : field_.resolution();
    if (!(step > 0) || !std::isfinite(step))
      throw InvalidArgument("ScanLikelihoodModel: the field's resolution " +
                            std::to_string(step) + " m cannot be the cache's step");
    const Box<2> b = field_.bounds();
    const Vec<2> size = b.size();
    if (!b.lo.allFinite() || !size.allFinite() || !(size.array() > 0).all())
      throw InvalidArgument("ScanLikelihoodModel: the field's bounds are empty or not finite");
    const double nx = std::floor(size.x() / step) + 2;
    const double ny = std::floor(size.y() / step) + 2;
    checkMemory(nx * ny, 2 * sizeof(std::atomic<float>),
                "scan likelihood cache (step " + std::to_string(step) + " m)");
    if (nx * ny > static_cast<double>(std::numeric_limits<int>::max()))
      throw ResourceLimit("ScanLikelihoodModel: a cache of " + formatCount(nx * ny) +
                          " nodes is too large; raise cacheResolution");
    cache_ = std::make_unique<Cache>();
    cache_->lo = b.lo;
    cache_->step = step;
    cache_->inverseStep = 1.0 / step;
    cache_->nx = static_cast<int>(nx);
    cache_->ny = static_cast<int>(ny);
    const std::size_t n = static_cast<std::size_t>(nx * ny);
    cache_->hit = std::make_unique<std::atomic<float>[]>(n);
    cache_->free = std::make_unique<std::atomic<float>[]>(n);
    cache_->reset();
  }
}

ScanLikelihoodModel::~ScanLikelihoodModel() = default;

void ScanLikelihoodModel::clearCache() {
  if (cache_) cache_->reset();
}

double ScanLikelihoodModel::distanceFrom(double p, const Vec<2>& gradient) const {
  if (p > options_.occupiedThreshold) return 0.0;
  const double spread = p * (1 - p);
  const double slope = gradient.norm();
  // ||grad z|| = ||grad p|| / (p (1 - p)); no slope (or a saturated p): nothing to follow.
  if (!(spread > 0) || !(slope > 0)) return options_.maxDistance;
  const double d = (logitOccupied_ - std::log(p / (1 - p))) * spread / slope;
  return std::isfinite(d) ? std::clamp(d, 0.0, options_.maxDistance) : options_.maxDistance;
}

double ScanLikelihoodModel::distanceToOccupied(const Vec<2>& x) const {
  Vec<2> gradient;
  const double p = field_.occupancy(x, gradient);
  return distanceFrom(p, gradient);
}

double ScanLikelihoodModel::freeOf(double p) const {
  return std::log(options_.freeOutlier + (1 - options_.freeOutlier) * (1 - p));
}

double ScanLikelihoodModel::exactHit(const Vec<2>& x) const {
  const double d = distanceToOccupied(x), s = options_.sigmaHit;
  return std::log(options_.zHit * std::exp(-0.5 * d * d / (s * s)) +
                  options_.zRandom / options_.randomRange);
}

double ScanLikelihoodModel::hitTerm(const Vec<2>& x) const {
  return cache_ ? cachedTerm(x, true) : exactHit(x);
}

double ScanLikelihoodModel::freeTerm(const Vec<2>& x) const {
  if (cache_) return cachedTerm(x, false);
  return freeOf(field_.occupancy(x));
}

double ScanLikelihoodModel::cachedTerm(const Vec<2>& x, bool hit) const {
  const Cache& c = *cache_;
  const double fx = (x.x() - c.lo.x()) * c.inverseStep;
  const double fy = (x.y() - c.lo.y()) * c.inverseStep;
  // Outside the lattice (or NaN): straight from the field.
  if (!(fx >= 0 && fy >= 0 && fx < c.nx - 1 && fy < c.ny - 1))
    return hit ? exactHit(x) : freeOf(field_.occupancy(x));
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double tx = fx - i, ty = fy - j;
  const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(c.nx) +
                        static_cast<std::size_t>(i);
  const std::size_t nx = static_cast<std::size_t>(c.nx);
  std::atomic<float>* table = (hit ? c.hit : c.free).get();
  float v[4] = {table[k].load(std::memory_order_relaxed),
                table[k + 1].load(std::memory_order_relaxed),
                table[k + nx].load(std::memory_order_relaxed),
                table[k + nx + 1].load(std::memory_order_relaxed)};
  // A node not computed yet (NaN, which the sum propagates) is filled with the one term asked
  // for: the free-space term needs no gradient, the cheaper query.
  if (std::isnan(v[0] + v[1] + v[2] + v[3])) {
    const std::size_t at[4] = {k, k + 1, k + nx, k + nx + 1};
    for (int n = 0; n < 4; ++n) {
      if (!std::isnan(v[n])) continue;
      const Vec<2> node(c.lo.x() + (i + (n & 1)) * c.step, c.lo.y() + (j + (n >> 1)) * c.step);
      v[n] = static_cast<float>(hit ? exactHit(node) : freeOf(field_.occupancy(node)));
      table[at[n]].store(v[n], std::memory_order_relaxed);
    }
  }
  return (1 - ty) * ((1 - tx) * v[0] + tx * v[1]) + ty * ((1 - tx) * v[2] + tx * v[3]);
}

PreparedScan ScanLikelihoodModel::prepare(const LaserScan& scan) const {
  if (scan.angles.size() != scan.ranges.size())
    throw InvalidArgument("ScanLikelihoodModel: " + std::to_string(scan.angles.size()) +
                          " beam angles but " + std::to_string(scan.ranges.size()) + " ranges");
  if (!std::isfinite(scan.x) || !std::isfinite(scan.y) || !std::isfinite(scan.theta))
    throw InvalidArgument("ScanLikelihoodModel: the scan's pose is not finite");
  PreparedScan out;
  out.origin = Vec<2>(scan.x, scan.y);
  const std::size_t step = static_cast<std::size_t>(options_.decimation);
  out.directions.reserve(scan.ranges.size() / step + 1);
  out.ranges.reserve(scan.ranges.size() / step + 1);
  for (std::size_t i = 0; i < scan.ranges.size(); i += step) {
    const double r = scan.ranges[i], a = scan.theta + scan.angles[i];
    // No return, beyond the range limit, or not a number: no evidence.
    if (!(r >= 0 && r < scan.maxRange && r <= options_.rangeLimit) || !std::isfinite(a))
      continue;
    out.directions.emplace_back(std::cos(a), std::sin(a));
    out.ranges.push_back(r);
  }
  return out;
}

double ScanLikelihoodModel::logLikelihood(const PreparedScan& scan, const Vec<3>& pose) const {
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const auto rotate = [&](const Vec<2>& v) {
    return Vec<2>(c * v.x() - s * v.y(), s * v.x() + c * v.y());
  };
  const Vec<2> origin = Vec<2>(pose.x(), pose.y()) + rotate(scan.origin);
  const int samples = options_.freeWeight > 0 ? options_.freeSamples : 0;
  double total = 0;
  for (std::size_t b = 0; b < scan.size(); ++b) {
    const Vec<2> u = rotate(scan.directions[b]);
    const double r = scan.ranges[b];
    total += cache_ ? cachedTerm(origin + r * u, true) : exactHit(origin + r * u);
    double freeSum = 0;
    for (int k = 0; k < samples; ++k) {
      const double t = r - options_.freeMargin - k * options_.freeStep;
      if (!(t > 0)) break;
      const Vec<2> x = origin + t * u;
      freeSum += cache_ ? cachedTerm(x, false) : freeOf(field_.occupancy(x));
    }
    total += options_.freeWeight * freeSum;
  }
  return total;
}

double ScanLikelihoodModel::logLikelihood(const LaserScan& scan) const {
  return logLikelihood(prepare(scan), Vec<3>::Zero());
}

}  // namespace sfgmp
