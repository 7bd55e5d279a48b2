#pragma once
/// \file sgd_schedule.hpp
/// \brief The order in which a Hilbert map on sparse features visits its observations in one
/// epoch of SGD, arranged so that the epoch runs on several cores and gives the same result on
/// any number of them.
///
/// The paper names multi-core SGD as future work. Lock-free ("Hogwild") updates would make the
/// map depend on thread timing; instead the epoch is partitioned by space:
///  - the observations are visited in a seeded random permutation, cut into rounds of consecutive
///    positions (HilbertMap chooses the cuts);
///  - the lattice is tiled by cells of W nodes per axis, W a multiple of the block edge large
///    enough that an observation in a cell only touches blocks of that cell and the blocks next
///    to it; a cell's colour is the parity of its coordinates (2^D colours);
///  - within a round the observations are grouped by colour, then by cell (in key order), and
///    keep their permutation order inside a cell.
/// Two cells of one colour are at least W nodes apart, so no feature is touched from both: the
/// groups of a phase (one colour of one round) can be trained concurrently, and the epoch equals
/// the serial SGD over order() exactly, whatever the number of threads. Step t of the epoch is
/// the t-th entry of order(), so the step size still decays with the number of steps taken.

#include "sfgmp/sparse_features.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace sfgmp {

/// \brief One epoch's visiting order for SGD on sparse features (see the file comment).
template <int D>
class SgdSchedule {
 public:
  /// \brief Groups `points` by the cells of `features`' lattice.
  SgdSchedule(const SparseFeatures<D>& features, const Eigen::Ref<const PointSet<D>>& points);

  /// \brief Rounds per epoch (unless rounds would be shorter than kMinRound).
  static constexpr std::size_t kRoundsPerEpoch = 8;
  /// \brief Shortest round (steps): a streamed scan is one round.
  static constexpr std::size_t kMinRound = 4096;
  /// \brief Largest L2 shrinkage within a round, as -log of the product of its factors.
  static constexpr double kMaxRoundShrink = 300.0;

  /// \brief Where the rounds of an epoch of n steps end: every max(kMinRound,
  /// ceil(n / kRoundsPerEpoch)) steps, and earlier where the sum of logShrink(t) (the log of step
  /// t's L2 factor 1 - eta_t l2, <= 0) since the round began falls below -kMaxRoundShrink, so that
  /// a common weight scale cannot underflow within a round. An empty logShrink never cuts.
  /// Within a round the order departs from the permutation only by colour and cell. Every round
  /// ends in a barrier per colour, so rounds are few (on a loaded machine a barrier can cost a
  /// time slice).
  static std::vector<std::size_t> roundEnds(std::size_t n,
                                            const std::function<double(std::size_t)>& logShrink);

  /// \brief Builds the epoch's order from the permutation (permutation[t] = the observation at
  /// position t) cut into rounds ending at the increasing positions `roundEnds` (the last is N).
  void build(const std::vector<std::uint32_t>& permutation,
             const std::vector<std::size_t>& roundEnds);

  /// \brief Cell edge W in lattice nodes.
  int cellEdge() const { return cellEdge_; }
  /// \brief Number of non-empty cells.
  std::size_t cells() const { return cellStart_.size() - 1; }
  /// \brief Phases per round (2^D colours).
  static constexpr int kColours = 1 << D;

  /// \brief The observations in visiting order (N).
  const std::vector<std::uint32_t>& order() const { return order_; }
  /// \brief For each visit t, the position of order()[t] in the permutation (N).
  const std::vector<std::uint32_t>& permutationPosition() const { return visitPosition_; }
  /// \brief Group g is order()[groupStart()[g], groupStart()[g + 1]): one cell's observations in
  /// one round.
  const std::vector<std::size_t>& groupStart() const { return groupStart_; }
  /// \brief Phase p (round p / kColours, colour p % kColours) holds groups
  /// [phaseStart()[p], phaseStart()[p + 1]); its groups touch disjoint blocks of features.
  const std::vector<std::size_t>& phaseStart() const { return phaseStart_; }

 private:
  int cellEdge_ = 0;
  std::vector<std::size_t> cellStart_;      // cells in (colour, key) order; CSR into members_
  std::vector<std::uint32_t> members_;      // observations of each cell
  std::vector<std::size_t> colourStart_;    // cells of colour c: [colourStart_[c], [c + 1])
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> visitPosition_;
  std::vector<std::size_t> groupStart_;
  std::vector<std::size_t> phaseStart_;
};

extern template class SgdSchedule<2>;
extern template class SgdSchedule<3>;

}  // namespace sfgmp
