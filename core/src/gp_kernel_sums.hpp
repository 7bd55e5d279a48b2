/// \file gp_kernel_sums.hpp
/// \brief The hot loop of a GP path's mean: sum_j k(t, s_j) beta_j and its first two
/// derivatives in t for squared-exponential value terms, vectorised, with the instruction set
/// picked when first called (AVX2 + FMA where the CPU has them).
#pragma once

namespace sfgmp::detail {

/// \brief Adds sum_j g(t - s_j) beta_j to value[0..dim) (and g', g'' to d1, d2 when not null),
/// g(r) = variance exp(-il2 r^2 / 2), s_j = times[j], beta_j = beta[dim j .. dim j + dim),
/// j < n; dim is 2 or 3. Equal to the closed form to a few ulp per term.
void seTermSums(int dim, double t, const double* times, const double* beta, int n, double il2,
                double variance, double* value, double* d1, double* d2);

/// \brief The baseline build (any x86-64 / other CPU), for tests.
void seTermSumsBaseline(int dim, double t, const double* times, const double* beta, int n,
                        double il2, double variance, double* value, double* d1, double* d2);

/// \brief The AVX2 + FMA build when this CPU and build have it (else null), for tests.
using SeTermSumsFunction = void (*)(int, double, const double*, const double*, int, double,
                                    double, double*, double*, double*);
SeTermSumsFunction seTermSumsAvx2IfSupported();

}  // namespace sfgmp::detail
