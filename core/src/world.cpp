/// \file world.cpp
/// \brief Simulated worlds: signed distance, random generation, §IV-A training data.

#include "sfgmp/world.hpp"

#include "sfgmp/random.hpp"

#include "planner_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <stdexcept>

namespace sfgmp {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <int D>
double discDistance(const Disc<D>& c, const Vec<D>& x, Vec<D>* gradient) {
  const Vec<D> v = x - c.centre;
  const double n = v.norm();
  if (gradient) {
    if (n > 0) {
      *gradient = v / n;
    } else {
      *gradient = Vec<D>::Zero();
      (*gradient)[0] = 1.0;
    }
  }
  return n - c.radius;
}

template <int D>
double boxDistance(const AlignedBox<D>& b, const Vec<D>& x, Vec<D>* gradient) {
  const Vec<D> v = x - b.centre;
  const Vec<D> q = v.cwiseAbs() - b.halfSize;
  const Vec<D> outside = q.cwiseMax(0.0);
  const double out = outside.norm();
  if (out > 0) {
    if (gradient) {
      for (int i = 0; i < D; ++i) (*gradient)[i] = (v[i] < 0 ? -1.0 : 1.0) * outside[i] / out;
    }
    return out;
  }
  int k = 0;
  const double in = q.maxCoeff(&k);
  if (gradient) {
    *gradient = Vec<D>::Zero();
    (*gradient)[k] = v[k] < 0 ? -1.0 : 1.0;
  }
  return in;
}

}  // namespace

template <int D>
double World<D>::signedDistance(const Vec<D>& x) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : discs) best = std::min(best, discDistance<D>(c, x, nullptr));
  for (const auto& b : boxes) best = std::min(best, boxDistance<D>(b, x, nullptr));
  return best;
}

template <int D>
double World<D>::signedDistance(const Vec<D>& x, Vec<D>& gradient) const {
  double best = std::numeric_limits<double>::infinity();
  gradient.setZero();
  Vec<D> g;
  for (const auto& c : discs) {
    const double d = discDistance<D>(c, x, &g);
    if (d < best) {
      best = d;
      gradient = g;
    }
  }
  for (const auto& b : boxes) {
    const double d = boxDistance<D>(b, x, &g);
    if (d < best) {
      best = d;
      gradient = g;
    }
  }
  return best;
}

template <int D>
SignedDistance<D> World<D>::signedDistanceFunction() const {
  World copy = *this;
  return [copy](const Vec<D>& x) { return copy.signedDistance(x); };
}

template <int D>
void World<D>::validate() const {
  if (!bounds.lo.allFinite() || !bounds.hi.allFinite() ||
      !(bounds.hi.array() > bounds.lo.array()).all())
    throw InvalidArgument("World: bounds must be finite with hi > lo");
  for (std::size_t i = 0; i < discs.size(); ++i)
    if (!discs[i].centre.allFinite() || !(discs[i].radius > 0) || !std::isfinite(discs[i].radius))
      throw InvalidArgument("World: disc " + std::to_string(i) + " is invalid");
  for (std::size_t i = 0; i < boxes.size(); ++i)
    if (!boxes[i].centre.allFinite() || !boxes[i].halfSize.allFinite() ||
        !(boxes[i].halfSize.array() > 0).all())
      throw InvalidArgument("World: box " + std::to_string(i) + " is invalid");
  if (!start.allFinite() || !goal.allFinite())
    throw InvalidArgument("World: start and goal must be finite");
}

template <int D>
void WorldOptions<D>::validate() const {
  validateFields(*this);
  if (!(bounds.hi.array() > bounds.lo.array()).all())
    throw InvalidArgument("WorldOptions::bounds must have hi > lo");
  if (!(maxRadius >= minRadius))
    throw InvalidArgument("WorldOptions: need 0 < minRadius <= maxRadius, got " +
                          std::to_string(minRadius) + ", " + std::to_string(maxRadius));
  if (!(maxHalfSize >= minHalfSize))
    throw InvalidArgument("WorldOptions: need 0 < minHalfSize <= maxHalfSize, got " +
                          std::to_string(minHalfSize) + ", " + std::to_string(maxHalfSize));
  if (!(startFraction.array() >= 0).all() || !(startFraction.array() <= 1).all() ||
      !(goalFraction.array() >= 0).all() || !(goalFraction.array() <= 1).all())
    throw InvalidArgument("WorldOptions: start/goal fractions must lie in [0, 1]");
  const Vec<D> room = bounds.size().array() - 2.0 * (boundaryMargin + maxRadius);
  const Vec<D> roomBox = bounds.size().array() - 2.0 * (boundaryMargin + maxHalfSize);
  if ((discs > 0 && !(room.array() > 0).all()) || (boxes > 0 && !(roomBox.array() > 0).all()))
    throw InvalidArgument("WorldOptions: obstacles do not fit inside the bounds and margin");
}

template <int D>
World<D> randomWorld(const WorldOptions<D>& o) {
  o.validate();
  Rng rng = Rng::unmixed(o.seed);
  World<D> w;
  w.bounds = o.bounds;
  const Vec<D> size = o.bounds.size();
  w.start = o.bounds.lo + o.startFraction.cwiseProduct(size);
  w.goal = o.bounds.lo + o.goalFraction.cwiseProduct(size);

  auto keepsEndpoints = [&](auto distance) {
    return distance(w.start) >= o.endpointClearance && distance(w.goal) >= o.endpointClearance;
  };
  // Bounding circles of the placed obstacles, for the minimum gap.
  std::vector<std::pair<Vec<D>, double>> placedCircles;
  auto keepsGap = [&](const Vec<D>& c, double r) {
    for (const auto& [pc, pr] : placedCircles)
      if ((c - pc).norm() - r - pr < o.minGap) return false;
    return true;
  };
  for (int i = 0; i < o.discs; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < o.maxAttempts && !placed; ++attempt) {
      Disc<D> c;
      c.radius = rng.uniform(o.minRadius, o.maxRadius);
      if (i == 0 && o.blockStraightLine) {
        const double f = rng.uniform(0.35, 0.65);
        Vec<D> dir = w.goal - w.start;
        Vec<D> side = Vec<D>::Zero();
        side[0] = -dir[1];
        side[1] = dir[0];
        if (side.norm() > 0) side.normalize();
        // Sideways offset of 0.3-0.7 radii to a random side: blocked, but not dead centre (a
        // gradient method cannot break that symmetry).
        const double magnitude = rng.uniform(0.3, 0.7);
        const double offset = magnitude * (rng.uniform() < 0.5 ? -1 : 1);
        c.centre = w.start + f * dir + offset * c.radius * side;
      } else {
        for (int k = 0; k < D; ++k)
          c.centre[k] = rng.uniform(o.bounds.lo[k] + o.boundaryMargin + c.radius,
                                     o.bounds.hi[k] - o.boundaryMargin - c.radius);
      }
      if (keepsEndpoints([&](const Vec<D>& x) { return discDistance<D>(c, x, nullptr); }) &&
          keepsGap(c.centre, c.radius)) {
        w.discs.push_back(c);
        placedCircles.emplace_back(c.centre, c.radius);
        placed = true;
      }
    }
    if (!placed)
      throw std::runtime_error("randomWorld: could not place disc " + std::to_string(i) +
                               " in " + std::to_string(o.maxAttempts) + " attempts");
  }
  for (int i = 0; i < o.boxes; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < o.maxAttempts && !placed; ++attempt) {
      AlignedBox<D> b;
      for (int k = 0; k < D; ++k) b.halfSize[k] = rng.uniform(o.minHalfSize, o.maxHalfSize);
      for (int k = 0; k < D; ++k)
        b.centre[k] = rng.uniform(o.bounds.lo[k] + o.boundaryMargin + b.halfSize[k],
                                   o.bounds.hi[k] - o.boundaryMargin - b.halfSize[k]);
      if (keepsEndpoints([&](const Vec<D>& x) { return boxDistance<D>(b, x, nullptr); }) &&
          keepsGap(b.centre, b.halfSize.norm())) {
        w.boxes.push_back(b);
        placedCircles.emplace_back(b.centre, b.halfSize.norm());
        placed = true;
      }
    }
    if (!placed)
      throw std::runtime_error("randomWorld: could not place box " + std::to_string(i) + " in " +
                               std::to_string(o.maxAttempts) + " attempts");
  }
  return w;
}

template <int D>
LabelledPoints<D> sampleTrainingData(const World<D>& world, const WorldSamplingOptions& o) {
  world.validate();
  validateFields(o);
  Rng rng = Rng::unmixed(o.seed);
  std::vector<Vec<D>> occupied, free;
  auto keepOccupied = [&](const Vec<D>& x) {
    if (!world.bounds.contains(x)) return;
    if (world.signedDistance(x) < -1e-9) return;  // on a boundary hidden inside another obstacle
    occupied.push_back(x);
  };
  // Occupied points uniformly on each obstacle boundary.
  for (const auto& c : world.discs) {
    const double measure = D == 2 ? 2 * kPi * c.radius : 4 * kPi * c.radius * c.radius;
    const int n = static_cast<int>(std::lround(o.occupiedPerMetre * measure));
    for (int i = 0; i < n; ++i) {
      Vec<D> dir;
      do {
        for (int k = 0; k < D; ++k) dir[k] = rng.normal();
      } while (dir.norm() < 1e-12);
      keepOccupied(c.centre + c.radius * dir.normalized());
    }
  }
  for (const auto& b : world.boxes) {
    // Faces: axis k, side +-1; measure of a face = product of the other edges.
    double faces[2 * D];
    double total = 0;
    for (int k = 0; k < D; ++k) {
      double m = 1;
      for (int j = 0; j < D; ++j)
        if (j != k) m *= 2 * b.halfSize[j];
      faces[2 * k] = faces[2 * k + 1] = m;
      total += 2 * m;
    }
    const int n = static_cast<int>(std::lround(o.occupiedPerMetre * total));
    for (int i = 0; i < n; ++i) {
      double pick = rng.uniform() * total;
      int f = 0;
      while (f < 2 * D - 1 && pick >= faces[f]) pick -= faces[f++];
      const int axis = f / 2;
      Vec<D> x;
      for (int k = 0; k < D; ++k)
        x[k] = b.centre[k] + (k == axis ? (f % 2 ? 1.0 : -1.0) * b.halfSize[k]
                                        : rng.uniform(-b.halfSize[k], b.halfSize[k]));
      keepOccupied(x);
    }
  }
  // Free points uniformly in the bounds, outside obstacles by more than the margin.
  const double volume = world.bounds.size().prod();
  const long draws = std::lround(o.freeDensity * volume);
  for (long i = 0; i < draws; ++i) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = rng.uniform(world.bounds.lo[k], world.bounds.hi[k]);
    if (world.signedDistance(x) > o.freeMargin) free.push_back(x);
  }
  LabelledPoints<D> data;
  data.resize(static_cast<Eigen::Index>(occupied.size() + free.size()));
  Eigen::Index r = 0;
  for (const auto& x : occupied) {
    data.points.row(r) = x.transpose();
    data.labels[r] = 1;
    data.scan[r++] = -1;
  }
  for (const auto& x : free) {
    data.points.row(r) = x.transpose();
    data.labels[r] = 0;
    data.scan[r++] = -1;
  }
  return data;
}

template struct World<2>;
template struct World<3>;
template struct WorldOptions<2>;
template struct WorldOptions<3>;
template World<2> randomWorld<2>(const WorldOptions<2>&);
template World<3> randomWorld<3>(const WorldOptions<3>&);
template LabelledPoints<2> sampleTrainingData<2>(const World<2>&, const WorldSamplingOptions&);
template LabelledPoints<3> sampleTrainingData<3>(const World<3>&, const WorldSamplingOptions&);

}  // namespace sfgmp
