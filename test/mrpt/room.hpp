#pragma once
/// \file room.hpp
/// \brief Fixture for the MRPT plugin tests: a square room (walls at |x| = |y| = half) with an
/// optional box obstacle, and exact laser scans of it by ray casting.

#include "sfgmp/dataset.hpp"
#include "sfgmp/types.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace sfgmp::test {

constexpr double kPi = 3.14159265358979323846;

/// \brief A square room [-half, half]^2 and an optional box obstacle inside it.
struct Room {
  double half = 5.0;             ///< half the room's side (m)
  std::optional<Box<2>> box;     ///< obstacle (m)

  /// \brief Distance along the unit ray s + r u to the first wall or obstacle face.
  double cast(const Vec<2>& s, const Vec<2>& u) const {
    // Leaving the room: the nearest positive slab exit.
    double r = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      if (u[k] > 1e-12) r = std::min(r, (half - s[k]) / u[k]);
      if (u[k] < -1e-12) r = std::min(r, (-half - s[k]) / u[k]);
    }
    if (box) {  // entering the box (slab method)
      double t0 = 0, t1 = std::numeric_limits<double>::infinity();
      bool miss = false;
      for (int k = 0; k < 2 && !miss; ++k) {
        if (std::abs(u[k]) < 1e-12) {
          if (s[k] < box->lo[k] || s[k] > box->hi[k]) miss = true;
          continue;
        }
        double a = (box->lo[k] - s[k]) / u[k], b = (box->hi[k] - s[k]) / u[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
      }
      if (!miss && t0 <= t1 && t0 > 0) r = std::min(r, t0);
    }
    return r;
  }

  /// \brief True when x is on a wall or obstacle face (within tol).
  bool onSurface(const Vec<2>& x, double tol) const {
    const bool wall =
        std::abs(std::abs(x.x()) - half) < tol || std::abs(std::abs(x.y()) - half) < tol;
    if (wall) return true;
    if (!box) return false;
    const Vec<2> c = 0.5 * (box->lo + box->hi), h = 0.5 * (box->hi - box->lo);
    const Vec<2> d = (x - c).cwiseAbs() - h;
    const double outside = d.cwiseMax(0.0).norm(), inside = std::min(d.maxCoeff(), 0.0);
    return std::abs(outside + inside) < tol;
  }
};

/// \brief The 10 m room with a 1 m x 1.6 m box at (0.5 .. 1.5, -0.8 .. 0.8): asymmetric, so a
/// pose in it is unambiguous.
inline Room roomWithBox() {
  Room room;
  Box<2> b;
  b.lo = Vec<2>(0.5, -0.8);
  b.hi = Vec<2>(1.5, 0.8);
  room.box = b;
  return room;
}

/// \brief An exact scan of `room` from sensor pose (x, y, theta): `beams` beams evenly from
/// `first` to `last` (rad, relative to theta), no-return (maxRange) where the ray would be
/// longer than maxRange.
inline LaserScan scanRoom(const Room& room, double x, double y, double theta, int beams,
                          double first, double last, double maxRange = 80.0) {
  LaserScan s;
  s.x = x;
  s.y = y;
  s.theta = theta;
  s.maxRange = maxRange;
  for (int i = 0; i < beams; ++i) {
    const double a = first + (last - first) * i / (beams - 1);
    const Vec<2> u(std::cos(theta + a), std::sin(theta + a));
    const double r = room.cast(Vec<2>(x, y), u);
    s.angles.push_back(a);
    s.ranges.push_back(r < maxRange ? r : maxRange);
  }
  return s;
}

/// \brief Full-circle scans (360 beams, 1 degree apart) of `room` from a few poses.
inline std::vector<LaserScan> roomScans(const Room& room, const std::vector<Vec<2>>& poses) {
  std::vector<LaserScan> scans;
  for (size_t k = 0; k < poses.size(); ++k)
    scans.push_back(scanRoom(room, poses[k].x(), poses[k].y(), 0.3 * static_cast<double>(k), 360,
                             -kPi, kPi - kPi / 180.0));
  return scans;
}

}  // namespace sfgmp::test
