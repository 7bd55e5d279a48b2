/// \file sgd_schedule.cpp
/// \brief The space-partitioned visiting order of parallel SGD (see sgd_schedule.hpp).

#include "sfgmp/sgd_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sfgmp {
namespace {

int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

template <int D>
SgdSchedule<D>::SgdSchedule(const SparseFeatures<D>& features,
                            const Eigen::Ref<const PointSet<D>>& points) {
  constexpr int kEdge = SparseFeatures<D>::kBlockEdge;
  // A point of cell k (lattice coordinates u in [kW, (k + 1) W) along an axis) touches nodes
  // within rho = r_c / spacing of u, so below (k + 1) W + rho; a point of cell k + 2 touches
  // nodes above (k + 2) W - rho. With W = 2 E ceil((rho + 1) / E) (E the block edge), the block
  // boundary B = (k + 1) W + E ceil((rho + 1) / E) lies strictly above the first set and at or
  // below the second (W - E ceil((rho + 1) / E) >= rho): cells of one colour touch disjoint
  // blocks, so even whole-row writes of neighbouring nodes cannot collide.
  const double rho = features.radius() / features.spacing();
  cellEdge_ = 2 * kEdge * static_cast<int>(std::ceil((rho + 1.0) / kEdge));
  const auto n = static_cast<std::size_t>(points.rows());
  if (n > UINT32_MAX) throw InvalidArgument("SgdSchedule: more than 2^32 observations");
  const Vec<D> origin = features.origin();
  const double spacing = features.spacing();

  // Cells by hash in order of first appearance, then renumbered in (colour, key) order.
  BlockIndex<D> ids;
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> cellOf(n);
  for (std::size_t p = 0; p < n; ++p) {
    typename BlockIndex<D>::Coords c;
    for (int i = 0; i < D; ++i) {
      const double u = (points(static_cast<Eigen::Index>(p), i) - origin[i]) / spacing;
      c[i] = floorDiv(static_cast<int>(std::floor(u)), cellEdge_);
    }
    const std::uint64_t key = BlockIndex<D>::pack(c);
    int id = ids.find(key);
    if (id < 0) {
      id = static_cast<int>(keys.size());
      ids.insert(key, id);
      keys.push_back(key);
    }
    cellOf[p] = static_cast<std::uint32_t>(id);
  }
  auto colour = [](std::uint64_t key) {
    const auto c = BlockIndex<D>::unpack(key);
    int k = 0;
    for (int i = 0; i < D; ++i) k |= (c[i] & 1) << i;
    return k;
  };
  std::vector<std::uint32_t> sorted(keys.size());
  std::iota(sorted.begin(), sorted.end(), 0u);
  std::sort(sorted.begin(), sorted.end(), [&](std::uint32_t a, std::uint32_t b) {
    const int ca = colour(keys[a]), cb = colour(keys[b]);
    return ca != cb ? ca < cb : keys[a] < keys[b];
  });
  std::vector<std::uint32_t> rank(keys.size());
  for (std::size_t r = 0; r < sorted.size(); ++r) rank[sorted[r]] = static_cast<std::uint32_t>(r);
  colourStart_.assign(kColours + 1, 0);
  for (std::uint32_t id : sorted) ++colourStart_[static_cast<std::size_t>(colour(keys[id])) + 1];
  for (int c = 0; c < kColours; ++c) colourStart_[c + 1] += colourStart_[c];

  cellStart_.assign(keys.size() + 1, 0);
  for (std::size_t p = 0; p < n; ++p) ++cellStart_[rank[cellOf[p]] + 1];
  for (std::size_t c = 0; c < keys.size(); ++c) cellStart_[c + 1] += cellStart_[c];
  members_.resize(n);
  std::vector<std::size_t> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (std::size_t p = 0; p < n; ++p) members_[fill[rank[cellOf[p]]]++] = static_cast<std::uint32_t>(p);
}

template <int D>
std::vector<std::size_t> SgdSchedule<D>::roundEnds(
    std::size_t n, const std::function<double(std::size_t)>& logShrink) {
  const std::size_t length = std::max(kMinRound, (n + kRoundsPerEpoch - 1) / kRoundsPerEpoch);
  std::vector<std::size_t> ends;
  std::size_t start = 0;
  double shrink = 0;
  for (std::size_t t = 0; t < n; ++t) {
    if (t - start == length || shrink < -kMaxRoundShrink) {
      ends.push_back(t);
      start = t;
      shrink = 0;
    }
    if (logShrink) shrink += logShrink(t);
  }
  ends.push_back(n);
  return ends;
}

template <int D>
void SgdSchedule<D>::build(const std::vector<std::uint32_t>& permutation,
                           const std::vector<std::size_t>& roundEnds) {
  const std::size_t n = members_.size();
  if (permutation.size() != n || roundEnds.empty() || roundEnds.back() != n)
    throw InvalidArgument("SgdSchedule::build: permutation or rounds do not cover the " +
                          std::to_string(n) + " observations");
  std::vector<std::uint32_t> position(n);
  for (std::size_t t = 0; t < n; ++t) position[permutation[t]] = static_cast<std::uint32_t>(t);
  // Each cell's observations in permutation order.
  std::vector<std::uint32_t> byPosition = members_;
  const auto nCells = static_cast<std::ptrdiff_t>(cells());
#pragma omp parallel for schedule(dynamic, 64) if (n > 100000)
  for (std::ptrdiff_t c = 0; c < nCells; ++c)
    std::sort(byPosition.begin() + static_cast<std::ptrdiff_t>(cellStart_[c]),
              byPosition.begin() + static_cast<std::ptrdiff_t>(cellStart_[c + 1]),
              [&](std::uint32_t a, std::uint32_t b) { return position[a] < position[b]; });

  order_.clear();
  order_.reserve(n);
  groupStart_.clear();
  phaseStart_.clear();
  std::vector<std::size_t> cursor(cellStart_.begin(), cellStart_.end() - 1);
  for (const std::size_t end : roundEnds) {
    for (int colour = 0; colour < kColours; ++colour) {
      phaseStart_.push_back(groupStart_.size());
      for (std::size_t c = colourStart_[colour]; c < colourStart_[colour + 1]; ++c) {
        std::size_t& k = cursor[c];
        const std::size_t first = order_.size();
        while (k < cellStart_[c + 1] && position[byPosition[k]] < end) order_.push_back(byPosition[k++]);
        if (order_.size() > first) groupStart_.push_back(first);
      }
    }
  }
  phaseStart_.push_back(groupStart_.size());
  groupStart_.push_back(order_.size());
  visitPosition_.resize(n);
  for (std::size_t t = 0; t < order_.size(); ++t) visitPosition_[t] = position[order_[t]];
  if (order_.size() != n)
    throw InvalidArgument("SgdSchedule::build: the rounds end before the last observation");
}

template class SgdSchedule<2>;
template class SgdSchedule<3>;

}  // namespace sfgmp
