/// \file gp_kernel_sums.cpp
/// \brief The baseline build of the term sums and the dispatch (gp_kernel_sums.hpp).

#include "gp_kernel_sums.hpp"

#define SFGMP_GP_SUMS seTermSumsBaseline
#include "gp_kernel_sums.inc"
#undef SFGMP_GP_SUMS

namespace sfgmp::detail {

#if defined(SFGMP_GP_SUMS_AVX2)
void seTermSumsAvx2(int dim, double t, const double* times, const double* beta, int n, double il2,
                    double variance, double* value, double* d1, double* d2);
#endif

SeTermSumsFunction seTermSumsAvx2IfSupported() {
#if defined(SFGMP_GP_SUMS_AVX2)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return &seTermSumsAvx2;
#endif
  return nullptr;
}

void seTermSums(int dim, double t, const double* times, const double* beta, int n, double il2,
                double variance, double* value, double* d1, double* d2) {
  static const SeTermSumsFunction avx2 = seTermSumsAvx2IfSupported();
  static const SeTermSumsFunction sums = avx2 ? avx2 : &seTermSumsBaseline;
  sums(dim, t, times, beta, n, il2, variance, value, d1, d2);
}

}  // namespace sfgmp::detail
