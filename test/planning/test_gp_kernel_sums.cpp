// The GP path's vectorised term sums (core/src/gp_kernel_sums.*) against the closed form with
// std::exp, in both builds (baseline and, on a CPU that has it, AVX2 + FMA): random terms near
// and far from t (the far ones underflow: exp of arguments below -708), 2D and 3D, any count
// (the chunk of 64 and its remainder).

#include "../../core/src/gp_kernel_sums.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using sfgmp::detail::SeTermSumsFunction;

void expectClosedForm(SeTermSumsFunction sums, int dim, int n, double lengthScale,
                      unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), coef(-2.0, 2.0);
  std::vector<double> times(static_cast<std::size_t>(n)), beta(static_cast<std::size_t>(dim * n));
  for (double& s : times) s = unit(rng);
  for (double& b : beta) b = coef(rng);
  const double il2 = 1.0 / (lengthScale * lengthScale), variance = 1.7;
  for (int trial = 0; trial < 20; ++trial) {
    const double t = unit(rng);
    double want[3][3] = {};  // value, d1, d2 per axis
    double scale = 0;         // sum of |terms|: the size rounding is relative to
    for (int j = 0; j < n; ++j) {
      const double r = t - times[static_cast<std::size_t>(j)];
      const double g = variance * std::exp(-0.5 * il2 * r * r);
      const double g1 = -il2 * r * g, g2 = il2 * (il2 * r * r - 1.0) * g;
      for (int d = 0; d < dim; ++d) {
        const double b = beta[static_cast<std::size_t>(dim * j + d)];
        want[0][d] += g * b;
        want[1][d] += g1 * b;
        want[2][d] += g2 * b;
      }
      scale += (std::abs(g) + std::abs(g1) + std::abs(g2)) * 2.0;
    }
    double got[3][3] = {{0.5, -0.25, 1.0}, {2.0, 0.0, -1.0}, {0.0, 3.0, 0.125}};  // added to
    const double before[3][3] = {{0.5, -0.25, 1.0}, {2.0, 0.0, -1.0}, {0.0, 3.0, 0.125}};
    sums(dim, t, times.data(), beta.data(), n, il2, variance, got[0], got[1], got[2]);
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) {
        const double expect = before[k][d] + (d < dim ? want[k][d] : 0.0);
        EXPECT_NEAR(got[k][d], expect, 1e-14 * (scale + 1.0))
            << "output " << k << " axis " << d << " dim " << dim << " n " << n;
      }
    // Value only: the derivative outputs are optional.
    double value[3] = {};
    sums(dim, t, times.data(), beta.data(), n, il2, variance, value, nullptr, nullptr);
    for (int d = 0; d < dim; ++d) EXPECT_NEAR(value[d], want[0][d], 1e-14 * (scale + 1.0));
  }
}

void expectAll(SeTermSumsFunction sums) {
  unsigned seed = 1;
  for (int dim : {2, 3})
    for (int n : {1, 7, 64, 65, 200})
      for (double l : {0.1, 0.0125, 0.001})  // 0.001: most terms underflow to 0
        expectClosedForm(sums, dim, n, l, seed++);
}

}  // namespace

TEST(GpKernelSums, BaselineEqualsTheClosedForm) { expectAll(&sfgmp::detail::seTermSumsBaseline); }

TEST(GpKernelSums, Avx2EqualsTheClosedFormWhereTheCpuHasIt) {
  const SeTermSumsFunction avx2 = sfgmp::detail::seTermSumsAvx2IfSupported();
  if (!avx2) GTEST_SKIP() << "this CPU or build has no AVX2 + FMA";
  expectAll(avx2);
}

TEST(GpKernelSums, TheDispatchedSumsEqualTheClosedForm) { expectAll(&sfgmp::detail::seTermSums); }
