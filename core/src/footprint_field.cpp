/// \file footprint_field.cpp
/// \brief The field seen through a robot footprint.

#include "sfgmp/footprint_field.hpp"

#include "sfgmp/random.hpp"         // mixSeed
#include "sfgmp/sfgmp_planner.hpp"  // discFootprint

#include <cmath>
#include <cstring>
#include <string>

namespace sfgmp {

template <int D>
FootprintField<D>::FootprintField(const OccupancyField<D>& field, std::vector<Point> body)
    : field_(field), body_(std::move(body)) {
  if (body_.empty()) throw InvalidArgument("FootprintField: the body has no points");
  for (const auto& u : body_)
    if (!u.allFinite()) throw InvalidArgument("FootprintField: a body point is not finite");
}

template <int D>
double FootprintField<D>::occupancy(const Point& x) const {
  double q = 0;
  for (const auto& u : body_) q = std::max(q, field_.occupancy(Point(x + u)));
  return q;
}

template <int D>
double FootprintField<D>::occupancy(const Point& x, Point& gradient) const {
  double q = -1;
  Point g;
  for (const auto& u : body_) {
    const double p = field_.occupancy(Point(x + u), g);
    if (p > q) {
      q = p;
      gradient = g;  // x + u moves with x: d(x + u)/dx = I
    }
  }
  return q;
}

template <int D>
std::uint64_t FootprintField<D>::revision() const {
  // A hash of (the wrapped field's revision, the body): a stamp of its own, never a counter
  // value in practice (stamps count up from 1; this is spread over 2^64).
  std::uint64_t h = mixSeed(field_.revision() ^ 0x466f6f747072696eULL);
  for (const auto& u : body_)
    for (int k = 0; k < D; ++k) {
      std::uint64_t bits = 0;
      const double v = u[k];
      std::memcpy(&bits, &v, sizeof bits);
      h = mixSeed(h ^ bits);
    }
  return h;
}

template <int D>
const OccupancyField<D>* FootprintField<D>::footprintBase(std::vector<Point>* body) const {
  if (body) *body = body_;
  return &field_;
}

template <int D>
std::vector<Vec<D>> discBody(double radius, double spacing) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw InvalidArgument("discBody: spacing must be positive, got " + std::to_string(spacing));
  const double pi = 3.14159265358979323846;
  // Circle: n chords of length <= spacing. Sphere: n Fibonacci points, each covering about
  // 4 pi r^2 / n, i.e. neighbours about sqrt(4 pi / n) r apart.
  const double n = D == 2 ? std::ceil(2 * pi * radius / spacing)
                          : std::ceil(4 * pi * radius * radius / (spacing * spacing));
  if (!(n < 1e6)) throw InvalidArgument("discBody: radius / spacing too large");
  return discFootprint<D>(radius, std::max(8, static_cast<int>(n)), true);
}

template class FootprintField<2>;
template class FootprintField<3>;
template std::vector<Vec<2>> discBody<2>(double, double);
template std::vector<Vec<3>> discBody<3>(double, double);

}  // namespace sfgmp
