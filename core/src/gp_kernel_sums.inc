// The squared-exponential term sums of a GP path's mean (gp_kernel_sums.hpp), compiled once per
// instruction set by gp_kernel_sums.cpp and gp_kernel_sums_avx2.cpp with SFGMP_GP_SUMS set to
// the function's name. Plain loops over stack arrays, no Eigen and no library templates, so the
// AVX2 object defines nothing that another object could share (no ODR risk).
//
// exp is evaluated branch-free so that the loops vectorise: Cody-Waite reduction x = k ln2 + r,
// |r| <= ln2 / 2, exp(r) by its Taylor polynomial of degree 13 (truncation < 1e-17 relative),
// 2^k by the exponent bits; arguments below -708 are raised to -708 (exp(-708) ~ 3e-308, far
// below a double's resolution beside the terms that matter). Error: a few ulp.

#include <cstdint>
#include <cstring>

namespace sfgmp {
namespace detail {
namespace {

constexpr int kChunk = 64;

inline double expNonPositive(double x) {
  x = x < -708.0 ? -708.0 : x;
  const double magic = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const double kd = x * 1.4426950408889634 + magic;
  const double k = kd - magic;
  const double r = (x - k * 0.693147180369123816490) - k * 1.90821492927058770002e-10;
  double p = 1.0 / 6227020800.0;  // 1 / 13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  std::int64_t kb, mb;
  std::memcpy(&kb, &kd, sizeof kb);
  std::memcpy(&mb, &magic, sizeof mb);
  const std::int64_t bits = (kb - mb + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

template <int D>
void sums(double t, const double* times, const double* beta, int n, double il2, double variance,
          double* value, double* d1, double* d2) {
  const bool derivs = d1 != nullptr || d2 != nullptr;
  double g0[kChunk], g1[kChunk], g2[kChunk];
  double v[D] = {}, a[D] = {}, b[D] = {};
  for (int j0 = 0; j0 < n; j0 += kChunk) {
    const int m = n - j0 < kChunk ? n - j0 : kChunk;
    const double* s = times + j0;
    for (int j = 0; j < m; ++j) {
      const double r = t - s[j];
      const double r2 = r * r;
      const double e = variance * expNonPositive(-0.5 * il2 * r2);
      g0[j] = e;
      g1[j] = -il2 * r * e;
      g2[j] = il2 * (il2 * r2 - 1.0) * e;
    }
    const double* bj = beta + D * j0;
    for (int j = 0; j < m; ++j)
      for (int d = 0; d < D; ++d) v[d] += g0[j] * bj[D * j + d];
    if (derivs)
      for (int j = 0; j < m; ++j)
        for (int d = 0; d < D; ++d) {
          a[d] += g1[j] * bj[D * j + d];
          b[d] += g2[j] * bj[D * j + d];
        }
  }
  for (int d = 0; d < D; ++d) {
    if (value) value[d] += v[d];
    if (d1) d1[d] += a[d];
    if (d2) d2[d] += b[d];
  }
}

}  // namespace

void SFGMP_GP_SUMS(int dim, double t, const double* times, const double* beta, int n, double il2,
                   double variance, double* value, double* d1, double* d2) {
  if (dim == 2)
    sums<2>(t, times, beta, n, il2, variance, value, d1, d2);
  else
    sums<3>(t, times, beta, n, il2, variance, value, d1, d2);
}

}  // namespace detail
}  // namespace sfgmp
