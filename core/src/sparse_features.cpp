/// \file sparse_features.cpp
/// \brief Truncated RBF features on a lattice stored in hashed blocks (see sparse_features.hpp).
///
/// Queries use the kernel's separability, exp(-gamma ||x - c||^2) = prod_i exp(-gamma dx_i^2):
/// the per-axis factors of the window around x are computed once (two exponentials per axis by
/// the Gaussian recurrence below), and each row of a block (kBlockEdge nodes along axis 0, one
/// cache line of weights) is one fixed-length loop over lanes that the compiler vectorises;
/// lanes outside the window carry a zero factor and drop out with the cutoff mask.

#include "sfgmp/sparse_features.hpp"

#include "feature_checks.hpp"
#include "sfgmp/memory_budget.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <string>
#include <vector>

// The row kernels are compiled for AVX2+FMA and AVX-512 as well as the baseline, and the best
// one the CPU supports is picked at load time (GCC/Clang function multi-versioning).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define SFGMP_ROW_KERNEL \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SFGMP_ROW_KERNEL
#endif

namespace sfgmp {
namespace {

constexpr int kEdge = 8;          // SparseFeatures<D>::kBlockEdge
constexpr int kMaxPerAxis = 64;   // SparseFeatures<D>::kMaxSpan
static_assert(SparseFeatures<2>::kBlockEdge == kEdge && SparseFeatures<3>::kBlockEdge == kEdge);
static_assert(SparseFeatures<2>::kMaxSpan == kMaxPerAxis);
// Node coordinates stay well inside the range whose blocks BlockIndex can key.
constexpr double kNodeLimit = double(BlockIndex<3>::kLimit) * kEdge - 4.0 * kMaxPerAxis;

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// floor / ceil of |v| < 2^31 without a libm call (the baseline x86-64 target has no roundsd).
inline int floorInt(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i);
}
inline int ceilInt(double v) {
  const int i = static_cast<int>(v);
  return i + (v > i);
}

// The nodes within the support radius along one axis: the window [first, first + count) and the
// blocks [blockFirst, blockFirst + blockCount) it overlaps; o0 = x_i - c_i of its first node.
struct AxisWindow {
  int first, count, blockFirst, blockCount;
  double o0;
};

// Window of coordinate x on an axis with node 0 at `origin`; false when no node is within rho
// nodes of x, or x is not finite / out of range.
inline bool axisWindow(double x, double origin, double spacing, double rho, AxisWindow& w) {
  const double u = (x - origin) / spacing;
  if (!(std::abs(u) < kNodeLimit)) return false;  // also catches NaN
  const int lo = ceilInt(u - rho), hi = floorInt(u + rho);
  if (lo > hi) return false;
  w.first = lo;
  w.count = std::min(hi - lo + 1, kMaxPerAxis);
  w.blockFirst = floorDiv(lo, kEdge);
  w.blockCount = floorDiv(lo + w.count - 1, kEdge) - w.blockFirst + 1;
  w.o0 = x - (origin + spacing * lo);
  return true;
}

// The 1D factors f_k = exp(-gamma d_k^2) and offsets d_k = o0 - k s of a window's n nodes.
//
// Along an axis the centres are s apart, so with d_k = d_0 - k s the factors obey
// f_{k+1} = f_k g_k, g_k = exp(gamma s (2 d_k - s)), g_{k+1} = g_k exp(-2 gamma s^2):
// two exponentials per axis instead of one per node. The relative error grows by about one
// ulp per node (< 1e-14 over a window); for cutoffs so small that g could overflow the factors
// are computed directly.
inline void axisFactors(double o0, int n, double spacing, double gamma, bool recurrence,
                        double ratioStep, double* f, double* d) {
  if (recurrence) {
    double fk = std::exp(-gamma * o0 * o0);
    double gk = std::exp(gamma * spacing * (2.0 * o0 - spacing));
    for (int k = 0; k < n; ++k) {
      d[k] = o0 - spacing * k;
      f[k] = fk;
      fk *= gk;
      gk *= ratioStep;
    }
  } else {
    for (int k = 0; k < n; ++k) {
      d[k] = o0 - spacing * k;
      f[k] = std::exp(-gamma * d[k] * d[k]);
    }
  }
}

// The row kernels: lanes l of a row hold p = a fx[l], the unshifted kernel value, masked by
// p > c (lanes outside the support have fx = 0, so p = 0). A row of kEdge doubles is handled as
// kEdge / 4 vectors of four (GCC/Clang vector extensions: one AVX2 register, two SSE2 ones).
using Row = SparseSupportRow;
constexpr int kWidth = 4;
constexpr int kParts = kEdge / kWidth;
typedef double Quad __attribute__((vector_size(kWidth * sizeof(double)), aligned(sizeof(double))));

// The helpers below are always inlined into the kernels, so no Quad crosses a call: GCC's note
// that passing such vectors changes the ABI without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
inline __attribute__((always_inline)) Quad load(const double* p) {
  return *reinterpret_cast<const Quad*>(p);
}
inline __attribute__((always_inline)) void store(double* p, const Quad& v) {
  *reinterpret_cast<Quad*>(p) = v;
}
inline __attribute__((always_inline)) Quad splat(double v) { return Quad{} + v; }
inline __attribute__((always_inline)) double sum(const Quad* v) {
  double s = 0;
  for (int h = 0; h < kParts; ++h)
    for (int l = 0; l < kWidth; ++l) s += v[h][l];
  return s;
}

SFGMP_ROW_KERNEL
double dotRows(const Row* rows, int nRows, const double* fx, const double* v, double c) {
  const Quad cut = splat(c), zero = Quad{};
  Quad z[kParts] = {};
  for (int r = 0; r < nRows; ++r) {
    for (int h = 0; h < kParts; ++h) {
      const Quad p = rows[r].a * load(fx + rows[r].lane + kWidth * h);
      const Quad all = load(v + rows[r].first + kWidth * h);  // loaded whole, then a blend
      const Quad w = p > cut ? all : zero;                    // as in gradientBody
      z[h] += w * (p - cut);
    }
  }
  return sum(z);
}

// Stores whole rows, lanes outside the support unchanged: SgdSchedule runs concurrently only
// points whose supports lie in disjoint blocks, so no other thread writes these rows meanwhile.
SFGMP_ROW_KERNEL
void axpyRows(const Row* rows, int nRows, const double* fx, double* v, double c, double scale) {
  const Quad cut = splat(c);
  for (int r = 0; r < nRows; ++r) {
    for (int h = 0; h < kParts; ++h) {
      const Quad p = rows[r].a * load(fx + rows[r].lane + kWidth * h);
      double* w = v + rows[r].first + kWidth * h;
      const Quad old = load(w);
      store(w, p > cut ? old + scale * (p - cut) : old);
    }
  }
}

// out = (sum w (p - c), sum w p d_0, sum w p d_1 [, sum w p d_2]).
template <bool kThree>
inline __attribute__((always_inline)) void gradientBody(const Row* rows, int nRows,
                                                        const double* fx, const double* fxo,
                                                        const double* v, double c, double* out) {
  const Quad cut = splat(c), zero = Quad{};
  Quad z[kParts] = {}, g0[kParts] = {}, g1[kParts] = {}, g2[kParts] = {};
  for (int r = 0; r < nRows; ++r) {
    const double a = rows[r].a, ad1 = a * rows[r].d1, ad2 = a * rows[r].d2;
    for (int h = 0; h < kParts; ++h) {
      const Quad lx = load(fx + rows[r].lane + kWidth * h);
      const Quad p = a * lx;
      const Quad all = load(v + rows[r].first + kWidth * h);
      const Quad w = p > cut ? all : zero;
      z[h] += w * (p - cut);
      g0[h] += w * (a * load(fxo + rows[r].lane + kWidth * h));
      g1[h] += w * (ad1 * lx);
      if constexpr (kThree) g2[h] += w * (ad2 * lx);
    }
  }
  out[0] = sum(z);
  out[1] = sum(g0);
  out[2] = sum(g1);
  out[3] = kThree ? sum(g2) : 0.0;
}

SFGMP_ROW_KERNEL
void gradientRows2(const Row* rows, int nRows, const double* fx, const double* fxo,
                   const double* v, double c, double* out) {
  gradientBody<false>(rows, nRows, fx, fxo, v, c, out);
}

SFGMP_ROW_KERNEL
void gradientRows3(const Row* rows, int nRows, const double* fx, const double* fxo,
                   const double* v, double c, double* out) {
  gradientBody<true>(rows, nRows, fx, fxo, v, c, out);
}

template <int D>
const Row* rowsOf(const typename SparseFeatures<D>::Support& s) {
  return s.rows.data();
}

}  // namespace

template <int D>
SparseFeatures<D>::SparseFeatures(const Vec<D>& origin, double spacing, double gamma,
                                  double cutoff)
    : origin_(origin), spacing_(spacing), gamma_(gamma), cutoff_(cutoff) {
  if (!origin.allFinite()) throw InvalidArgument("sparse features: non-finite origin");
  init();
}

template <int D>
SparseFeatures<D>::SparseFeatures(const Box<D>& bounds, double spacing, double gamma,
                                  double cutoff)
    : origin_(bounds.lo), spacing_(spacing), gamma_(gamma), cutoff_(cutoff) {
  if (!bounds.lo.allFinite() || !bounds.hi.allFinite() ||
      (bounds.hi.array() < bounds.lo.array()).any())
    throw InvalidArgument("sparse features: invalid bounds");
  init();
  // The nodes of the box are 0 .. n_i - 1 on axis i, n_i the smallest count reaching hi.
  Block hi;
  double total = 1;
  for (int i = 0; i < D; ++i) {
    const double n = std::floor((bounds.hi[i] - bounds.lo[i]) / spacing_) + 1;
    if (!(n < kNodeLimit))
      throw InvalidArgument("sparse features: grid too large for spacing " +
                            std::to_string(spacing_));
    const int nodes = static_cast<int>(n) + (bounds.lo[i] + (n - 1) * spacing_ < bounds.hi[i]);
    hi[i] = floorDiv(nodes - 1, kEdge);
    total *= hi[i] + 1;
  }
  const std::string what = "sparse features over the box (spacing " + std::to_string(spacing_) + " m)";
  checkCapacity(total, 8.0, what);
  std::vector<Block> all;
  all.reserve(static_cast<std::size_t>(total));
  Block b = Block::Zero();
  while (true) {
    all.push_back(b);
    int i = 0;
    while (i < D && b[i] == hi[i]) b[i++] = 0;
    if (i == D) break;
    ++b[i];
  }
  addBlocks(all, 8.0, what);
}

template <int D>
void SparseFeatures<D>::init() {
  detail::requirePositive(spacing_, "sparse features: spacing");
  detail::requirePositive(gamma_, "sparse features: gamma");
  if (!(cutoff_ > 0 && cutoff_ < 1))
    throw InvalidArgument("sparse features: cutoff must lie in (0, 1), got " +
                          std::to_string(cutoff_));
  radius_ = std::sqrt(std::log(1.0 / cutoff_) / gamma_);
  const double span = std::floor(2 * radius_ / spacing_) + 1;
  if (!(span <= kMaxPerAxis))  // also a NaN or infinite span (tiny gamma or spacing)
    throw InvalidArgument("sparse features: support radius " + std::to_string(radius_) +
                          " m spans more than " + std::to_string(kMaxPerAxis) +
                          " nodes of spacing " + std::to_string(spacing_) +
                          " m; raise gamma or the cutoff");
  span_ = static_cast<int>(span);
  maxActive_ = 1;
  for (int i = 0; i < D; ++i) maxActive_ *= span_;
  // g_k <= exp(4 ln(1 / cutoff)) along the recurrence: keep it far from overflow.
  recurrence_ = std::log(1.0 / cutoff_) < 150.0;
  ratioStep_ = std::exp(-2.0 * gamma_ * spacing_ * spacing_);
}

template <int D>
double SparseFeatures<D>::blockMeasure() const {
  return std::pow(kBlockEdge * spacing_, D);
}

template <int D>
std::size_t SparseFeatures<D>::memoryBytes() const {
  return index_.memoryBytes() + blocks_.capacity() * sizeof(Block);
}

template <int D>
void SparseFeatures<D>::checkCapacity(double blocks, double bytesPerFeature,
                                      const std::string& what) const {
  const double features = blocks * kBlockSize;
  if (features > static_cast<double>(INT_MAX))
    throw ResourceLimit(what + ": " + formatCount(features) + " features in " +
                        formatCount(blocks) + " blocks is more than the " +
                        formatCount(INT_MAX) + " supported");
  checkMemory(features, bytesPerFeature, what);
}

template <int D>
int SparseFeatures<D>::slot(const Block& b) const {
  if (!BlockIndex<D>::inRange(b)) return -1;
  return index_.find(BlockIndex<D>::pack(b));
}

template <int D>
typename SparseFeatures<D>::Node SparseFeatures<D>::node(int j) const {
  if (j < 0 || j >= size())
    throw InvalidArgument("sparse features: feature index " + std::to_string(j) +
                          " out of range [0, " + std::to_string(size()) + ")");
  const Block& b = blocks_[static_cast<std::size_t>(j / kBlockSize)];
  int local = j % kBlockSize;
  Node n;
  for (int i = 0; i < D; ++i) {
    n[i] = kBlockEdge * b[i] + local % kBlockEdge;
    local /= kBlockEdge;
  }
  return n;
}

template <int D>
Vec<D> SparseFeatures<D>::centre(int j) const {
  return origin_ + spacing_ * node(j).template cast<double>();
}

template <int D>
typename SparseFeatures<D>::Node SparseFeatures<D>::nearestNode(const Vec<D>& x) const {
  Node n;
  for (int i = 0; i < D; ++i) {
    const double u = std::round((x[i] - origin_[i]) / spacing_);
    if (!(std::abs(u) < kNodeLimit))
      throw InvalidArgument("sparse features: point outside the lattice's range");
    n[i] = static_cast<int>(u);
  }
  return n;
}

template <int D>
void SparseFeatures<D>::addBlocks(const std::vector<Block>& blocks, double bytesPerFeature,
                                  const std::string& what) {
  checkCapacity(static_cast<double>(blocks_.size() + blocks.size()), bytesPerFeature, what);
  index_.reserve(blocks_.size() + blocks.size());
  blocks_.reserve(blocks_.size() + blocks.size());
  for (const Block& b : blocks) {
    if (!BlockIndex<D>::inRange(b))
      throw InvalidArgument(what + ": block coordinate out of range");
    if (!index_.insert(BlockIndex<D>::pack(b), static_cast<int>(blocks_.size())))
      throw InvalidArgument(what + ": block listed twice");
    blocks_.push_back(b);
  }
}

template <int D>
Eigen::Index SparseFeatures<D>::allocate(const Eigen::Ref<const PointSet<D>>& points,
                                         double bytesPerFeature, const std::string& what) {
  const double rho = radius_ / spacing_;
  BlockIndex<D> fresh;
  std::vector<std::uint64_t> keys;
  std::array<int, D> lastLo{}, lastHi{};
  bool haveLast = false;
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    std::array<int, D> lo{}, hi{};
    bool empty = false;
    for (int i = 0; i < D; ++i) {
      const double x = points(p, i);
      const double u = (x - origin_[i]) / spacing_;
      if (!(std::abs(u) < kNodeLimit))
        throw InvalidArgument(what + ": point " + std::to_string(p) +
                              (std::isfinite(x) ? " lies outside the feature lattice's range ("
                                                  "more than " +
                                                      formatCount(kNodeLimit * spacing_) +
                                                      " m from its origin)"
                                                : " has a non-finite coordinate"));
      const int loN = ceilInt(u - rho), hiN = floorInt(u + rho);
      if (loN > hiN) {
        empty = true;
        break;
      }
      lo[static_cast<std::size_t>(i)] = floorDiv(loN, kBlockEdge);
      hi[static_cast<std::size_t>(i)] = floorDiv(hiN, kBlockEdge);
    }
    if (empty || (haveLast && lo == lastLo && hi == lastHi)) continue;
    lastLo = lo;
    lastHi = hi;
    haveLast = true;
    Block b;
    for (int i = 0; i < D; ++i) b[i] = lo[static_cast<std::size_t>(i)];
    while (true) {
      const std::uint64_t key = BlockIndex<D>::pack(b);
      if (index_.find(key) < 0 && fresh.insert(key, 0)) keys.push_back(key);
      int i = 0;
      while (i < D && b[i] == hi[static_cast<std::size_t>(i)]) {
        b[i] = lo[static_cast<std::size_t>(i)];
        ++i;
      }
      if (i == D) break;
      ++b[i];
    }
  }
  if (keys.empty()) return 0;
  // Z-order keeps blocks that are neighbours in space close in memory.
  std::sort(keys.begin(), keys.end(), [](std::uint64_t a, std::uint64_t b) {
    return BlockIndex<D>::morton(a) < BlockIndex<D>::morton(b);
  });
  std::vector<Block> blocks;
  blocks.reserve(keys.size());
  for (std::uint64_t k : keys) blocks.push_back(BlockIndex<D>::unpack(k));
  addBlocks(blocks, bytesPerFeature, what);
  return static_cast<Eigen::Index>(blocks.size());
}

template <int D>
bool SparseFeatures<D>::support(const Vec<D>& x, Support& s) const {
  s.nRows = 0;
  if (blocks_.empty()) return false;
  const double rho = radius_ / spacing_;
  std::array<AxisWindow, D> w;
  for (int i = 0; i < D; ++i)
    if (!axisWindow(x[i], origin_[i], spacing_, rho, w[i])) return false;
  // Axis 0 on lanes aligned to the window's first block: lane l is node kEdge blockFirst + l;
  // lanes outside the window are zero.
  const int shift = w[0].first - kEdge * w[0].blockFirst;
  for (int b = 0; b < w[0].blockCount; ++b)
    for (int l = 0; l < kEdge; ++l) s.fx[kEdge * b + l] = s.fxo[kEdge * b + l] = 0.0;
  double d[kMaxPerAxis];
  axisFactors(w[0].o0, w[0].count, spacing_, gamma_, recurrence_, ratioStep_, s.fx + shift, d);
  for (int k = 0; k < w[0].count; ++k) s.fxo[shift + k] = s.fx[shift + k] * d[k];
  s.d0 = w[0].o0 + spacing_ * shift;
  // Axes 1 (and 2): factors and offsets by window position.
  double f1[kMaxPerAxis], d1[kMaxPerAxis], f2[kMaxPerAxis], d2[kMaxPerAxis];
  axisFactors(w[1].o0, w[1].count, spacing_, gamma_, recurrence_, ratioStep_, f1, d1);
  if constexpr (D == 3)
    axisFactors(w[2].o0, w[2].count, spacing_, gamma_, recurrence_, ratioStep_, f2, d2);
  std::size_t maxRows = static_cast<std::size_t>(w[0].blockCount);
  for (int i = 1; i < D; ++i) maxRows *= static_cast<std::size_t>(w[i].count);
  if (s.rows.size() < maxRows) s.rows.resize(maxRows);
  Row* out = s.rows.data();
  int nRows = 0;
  const double c = cutoff_;
  // Blocks with axis 0 fastest; inside a block, rows by axis 2 then axis 1.
  const int bz0 = D == 3 ? w[D - 1].blockFirst : 0, bzN = D == 3 ? w[D - 1].blockCount : 1;
  for (int bz = bz0; bz < bz0 + bzN; ++bz) {
    int z0 = 0, z1 = 1;
    if constexpr (D == 3) {
      z0 = std::max(w[2].first, kEdge * bz) - w[2].first;
      z1 = std::min(w[2].first + w[2].count, kEdge * (bz + 1)) - w[2].first;
    }
    for (int by = w[1].blockFirst; by < w[1].blockFirst + w[1].blockCount; ++by) {
      const int y0 = std::max(w[1].first, kEdge * by) - w[1].first;
      const int y1 = std::min(w[1].first + w[1].count, kEdge * (by + 1)) - w[1].first;
      for (int bx = w[0].blockFirst; bx < w[0].blockFirst + w[0].blockCount; ++bx) {
        Block b;
        b[0] = bx;
        b[1] = by;
        if constexpr (D == 3) b[2] = bz;
        const int slotIndex = index_.find(BlockIndex<D>::pack(b));  // b is in range (kNodeLimit)
        if (slotIndex < 0) continue;
        const int base = slotIndex * kBlockSize;
        const int lane = kEdge * (bx - w[0].blockFirst);
        for (int kz = z0; kz < z1; ++kz) {
          double az = 1.0, dz = 0.0;
          int zBase = base;
          if constexpr (D == 3) {
            az = f2[kz];
            dz = d2[kz];
            zBase += (w[2].first + kz - kEdge * bz) * kEdge * kEdge;
          }
          const int yBase = zBase + (w[1].first - kEdge * by) * kEdge;
          for (int ky = y0; ky < y1; ++ky) {
            const double a = az * f1[ky];
            if (!(a > c)) continue;  // f_0 <= 1 on the row: nothing above the cutoff
            Row& r = out[nRows++];
            r.first = yBase + ky * kEdge;
            r.lane = lane;
            r.a = a;
            r.d1 = d1[ky];
            r.d2 = dz;
          }
        }
      }
    }
  }
  s.nRows = nRows;
  return nRows > 0;
}

template <int D>
double SparseFeatures<D>::dot(const Support& s, const double* v) const {
  const double norm = 1.0 / (1.0 - cutoff_);  // as dot() with the gradient, to round alike
  return dotRows(rowsOf<D>(s), s.nRows, s.fx, v, cutoff_) * norm;
}

template <int D>
double SparseFeatures<D>::dot(const Support& s, const double* v, Vec<D>& gradient) const {
  double sums[4];
  if constexpr (D == 2)
    gradientRows2(rowsOf<D>(s), s.nRows, s.fx, s.fxo, v, cutoff_, sums);
  else
    gradientRows3(rowsOf<D>(s), s.nRows, s.fx, s.fxo, v, cutoff_, sums);
  const double norm = 1.0 / (1.0 - cutoff_);
  for (int i = 0; i < D; ++i) gradient[i] = -2.0 * gamma_ * norm * sums[1 + i];
  return sums[0] * norm;
}

template <int D>
void SparseFeatures<D>::axpy(const Support& s, double a, double* v) const {
  axpyRows(rowsOf<D>(s), s.nRows, s.fx, v, cutoff_, a / (1.0 - cutoff_));
}

namespace {

// Per-thread scratch for the FeatureMap interface's one-shot calls.
template <int D>
typename SparseFeatures<D>::Support& scratchSupport() {
  thread_local typename SparseFeatures<D>::Support s;
  return s;
}

}  // namespace

template <int D>
void SparseFeatures<D>::evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const {
  row.size = 0;
  Support& s = scratchSupport<D>();
  if (!support(x, s)) return;
  row.reserve(maxActive_, withJacobian);
  const double norm = 1.0 / (1.0 - cutoff_);
  const double jac = -2.0 * gamma_ * norm;
  for (int r = 0; r < s.nRows; ++r) {
    const typename Support::Row& sr = s.rows[static_cast<std::size_t>(r)];
    for (int l = 0; l < kEdge; ++l) {
      const double p = sr.a * s.fx[sr.lane + l];
      if (!(p > cutoff_)) continue;
      const auto n = static_cast<std::size_t>(row.size++);
      row.index[n] = sr.first + l;
      row.value[n] = (p - cutoff_) * norm;
      if (withJacobian) {
        Vec<D> g;
        g[0] = jac * (s.d0 - spacing_ * (sr.lane + l)) * p;
        g[1] = jac * sr.d1 * p;
        if constexpr (D == 3) g[2] = jac * sr.d2 * p;
        row.jacobian[n] = g;
      }
    }
  }
}

template <int D>
double SparseFeatures<D>::dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const {
  if (gradient) gradient->setZero();
  Support& s = scratchSupport<D>();
  if (!support(x, s)) return 0.0;
  if (gradient) return dot(s, v.data(), *gradient);
  return dot(s, v.data());
}

template <int D>
std::unique_ptr<FeatureMap<D>> SparseFeatures<D>::clone() const {
  return std::make_unique<SparseFeatures<D>>(*this);
}

template class SparseFeatures<2>;
template class SparseFeatures<3>;

}  // namespace sfgmp
