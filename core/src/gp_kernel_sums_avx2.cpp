/// \file gp_kernel_sums_avx2.cpp
/// \brief The AVX2 + FMA build of the term sums (core/CMakeLists.txt compiles this file alone
/// with -mavx2 -mfma; gp_kernel_sums.cpp calls it only on a CPU that has both).

#if defined(SFGMP_GP_SUMS_AVX2)
#define SFGMP_GP_SUMS seTermSumsAvx2
#include "gp_kernel_sums.inc"
#endif
