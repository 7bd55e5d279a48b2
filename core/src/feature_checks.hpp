#pragma once
/// \file feature_checks.hpp
/// \brief Private argument checks shared by the feature maps.

namespace sfgmp::detail {

/// \brief Throws InvalidArgument "<what> must be a positive number, got v" unless v is finite
/// and > 0.
void requirePositive(double v, const char* what);

}  // namespace sfgmp::detail
