#pragma once
/// \file logistic_room.hpp
/// \brief An analytic occupancy field for core tests: a square room (walls at |x|, |y| = half,
/// solid beyond) with a box inside, whose occupancy has a logistic profile across every surface,
/// p(x) = sigma(k (w - s(x))), s the distance to the nearest surface. Distances, ranges and level
/// sets are known in closed form.

#include "sfgmp/occupancy_field.hpp"

#include <algorithm>
#include <cmath>

namespace sfgmp::test {

// Walls at |x| = half and |y| = half, plus a box [bx0, bx1] x [by0, by1] inside.
/// \brief See the file comment.
class LogisticRoom final : public sfgmp::OccupancyField<2> {
 public:
  double half = 4.0, k = 30.0, w = 0.1;
  double bx0 = 0.5, bx1 = 1.5, by0 = -1.0, by1 = 0.2;

  // Distance to the nearest wall or box face (outside the box), and its gradient.
  double distance(const Vec<2>& x, Vec<2>& g) const {
    double best = half - x.x();
    g = Vec<2>(-1, 0);
    const auto consider = [&](double d, const Vec<2>& dir) {
      if (d < best) best = d, g = dir;
    };
    consider(half + x.x(), Vec<2>(1, 0));
    consider(half - x.y(), Vec<2>(0, -1));
    consider(half + x.y(), Vec<2>(0, 1));
    // The box: distance from outside (points inside count as on its surface).
    const double dx = std::max({bx0 - x.x(), 0.0, x.x() - bx1});
    const double dy = std::max({by0 - x.y(), 0.0, x.y() - by1});
    const double db = std::hypot(dx, dy);
    if (db > 1e-12) consider(db, Vec<2>((x.x() < bx0 ? -dx : dx) / db, (x.y() < by0 ? -dy : dy) / db));
    else consider(0.0, Vec<2>(1, 0));
    return best;
  }
  double occupancy(const Vec<2>& x) const override {
    Vec<2> g;
    return 1 / (1 + std::exp(-k * (w - distance(x, g))));
  }
  double occupancy(const Vec<2>& x, Vec<2>& gradient) const override {
    Vec<2> g;
    const double p = 1 / (1 + std::exp(-k * (w - distance(x, g))));
    gradient = -k * p * (1 - p) * g;
    return p;
  }
  sfgmp::Box<2> bounds() const override {
    sfgmp::Box<2> b;
    b.lo = Vec<2>(-half - 0.5, -half - 0.5);
    b.hi = Vec<2>(half + 0.5, half + 0.5);
    return b;
  }
  double resolution() const override { return 0.05; }

  // The exact range along a ray from inside the room to the first surface (s = 0).
  double cast(const Vec<2>& s, double heading) const {
    const Vec<2> u(std::cos(heading), std::sin(heading));
    double t = 0;
    Vec<2> g;
    for (int i = 0; i < 10000; ++i) {  // sphere tracing: s is a distance bound
      const double d = distance(s + t * u, g);
      if (d < 1e-9) break;
      t += d;
    }
    return t;
  }
};

}  // namespace sfgmp::test
