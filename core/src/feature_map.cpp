/// \file feature_map.cpp
/// \brief Feature kinds by name, and the grow-only feature row.

#include "sfgmp/feature_map.hpp"

#include "feature_checks.hpp"

#include <cmath>
#include <string>

namespace sfgmp {

std::string toString(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::Sparse: return "sparse";
    case FeatureKind::Fourier: return "fourier";
    case FeatureKind::Nystrom: return "nystrom";
  }
  return "unknown";
}

FeatureKind featureKindFromString(const std::string& name) {
  if (name == "sparse") return FeatureKind::Sparse;
  if (name == "fourier") return FeatureKind::Fourier;
  if (name == "nystrom") return FeatureKind::Nystrom;
  throw InvalidArgument("unknown feature type '" + name +
                        "' (expected sparse, fourier or nystrom)");
}

template <int D>
void FeatureRow<D>::reserve(int n, bool withJacobian) {
  const auto m = static_cast<size_t>(n);
  if (index.size() < m) {
    index.resize(m);
    value.resize(m);
  }
  if (withJacobian && jacobian.size() < m) jacobian.resize(m);
}

namespace detail {

void requirePositive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw InvalidArgument(std::string(what) + " must be a positive number, got " +
                          std::to_string(v));
}

}  // namespace detail

template struct FeatureRow<2>;
template struct FeatureRow<3>;

}  // namespace sfgmp
