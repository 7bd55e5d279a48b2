#pragma once
/// \file statistics.hpp
/// \brief Summary statistics of samples, one definition each for the whole project (the
/// experiments, the benchmarks and the MRPT baseline's timings all use these).

#include <vector>

namespace sfgmp {

/// \brief Arithmetic mean; NaN for an empty sample.
double mean(const std::vector<double>& v);

/// \brief Sample standard deviation (divisor n - 1); 0 for one value, NaN for none.
double sampleStd(const std::vector<double>& v);

/// \brief Median: the middle value of the sorted sample, the mean of the two middle values
/// for an even count; NaN for an empty sample.
double median(std::vector<double> v);

}  // namespace sfgmp
