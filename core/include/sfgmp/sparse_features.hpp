#pragma once
/// \file sparse_features.hpp
/// \brief RBF features centred on a regular lattice and cut off below a threshold, stored in
/// hashed blocks where data have touched them (Ramos & Ott 2015's sparse features).

#include "sfgmp/block_index.hpp"
#include "sfgmp/feature_map.hpp"

#include <string>
#include <vector>

namespace sfgmp {

/// \brief One block row inside the support of sparse features at a point (see
/// SparseFeatures::Support).
struct SparseSupportRow {
  int first;  ///< feature index of the row's first node
  int lane;   ///< offset of the row's block in the support's lanes (a multiple of the block edge)
  double a;   ///< prod over axes i > 0 of exp(-gamma d_i^2)
  double d1;  ///< offset x_1 - c_1 of the row (m)
  double d2;  ///< offset x_2 - c_2 of the row (3D; m)
};

/// \brief RBF features centred on the nodes of an unbounded regular lattice, truncated below
/// `cutoff`, that exist only in the blocks allocated so far.
///
/// phi_j(x) = max(0, exp(-gamma ||x - c_j||^2) - cutoff) / (1 - cutoff): shifted so that it
/// is continuous where it vanishes, at radius r_c = sqrt(ln(1 / cutoff) / gamma). Node n (integer
/// lattice coordinates) sits at c = origin + spacing * n.
///
/// Storage follows the data, not the bounding box: nodes are grouped in blocks of kBlockEdge^D,
/// and a block exists only once allocate() has been given a point whose support reaches it (or
/// the box constructor covered it). A hash of block coordinates (BlockIndex) gives each block a
/// slot, and feature j = slot * kBlockSize + (n_0 + kBlockEdge (n_1 + kBlockEdge n_2)) with n the
/// node's offset inside its block, so the weights of a block are contiguous and a row of it is one
/// cache line. Where no block exists phi(x) has no entries: w^T phi(x) = 0, the prior p = 0.5 with
/// zero gradient, at no memory cost. Blocks are only ever added, so feature indices stay valid.
template <int D>
class SparseFeatures final : public FeatureMap<D> {
 public:
  /// \brief Nodes per block along each axis.
  static constexpr int kBlockEdge = 8;
  /// \brief Nodes per block.
  static constexpr int kBlockSize = D == 2 ? 64 : 512;
  /// \brief Integer coordinates of a block (its nodes are kBlockEdge * b + [0, kBlockEdge)).
  using Block = typename BlockIndex<D>::Coords;
  /// \brief Integer lattice coordinates of a node.
  using Node = Eigen::Matrix<int, D, 1>;
  /// \brief Largest support along one axis, in nodes.
  static constexpr int kMaxSpan = 64;
  /// \brief Lanes along axis 0 that a support can cover (whole blocks).
  static constexpr int kSupportLanes = (kMaxSpan / kBlockEdge + 2) * kBlockEdge;

  /// \brief The part of phi(x) that lies in allocated blocks, row by row (a row: kBlockEdge nodes
  /// along axis 0 of one block, contiguous in the weights), prepared once for several passes over
  /// the same weights (an SGD step reads, then writes them). Grow-only scratch.
  struct Support {
    /// \brief One block row inside the support.
    using Row = SparseSupportRow;
    std::vector<Row> rows;         ///< the rows (first nRows valid)
    int nRows = 0;                 ///< rows in use
    double fx[kSupportLanes];      ///< exp(-gamma d_0^2) per lane, 0 outside the support
    double fxo[kSupportLanes];     ///< fx * d_0 per lane
    double d0 = 0;                 ///< d_0 = x_0 - c_0 of lane 0 (m); lane l: d0 - l spacing
  };

  /// \brief The lattice with node 0 at `origin` and nodes `spacing` apart (m), no blocks yet.
  SparseFeatures(const Vec<D>& origin, double spacing, double gamma, double cutoff = 1e-3);
  /// \brief The lattice with node 0 at bounds.lo and every block holding a node of `bounds`
  /// allocated: a dense grid over the box. Checks the memory budget first.
  SparseFeatures(const Box<D>& bounds, double spacing, double gamma, double cutoff = 1e-3);

  FeatureKind kind() const override { return FeatureKind::Sparse; }
  int size() const override { return static_cast<int>(blocks_.size()) * kBlockSize; }
  int maxActive() const override { return maxActive_; }
  double gamma() const override { return gamma_; }
  double lengthScale() const override { return spacing_; }
  void evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const override;
  double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const override;
  std::size_t memoryBytes() const override;
  std::unique_ptr<FeatureMap<D>> clone() const override;

  /// \brief The support of phi at x in allocated blocks; false (and s.nRows = 0) when phi(x) has
  /// no entries there.
  bool support(const Vec<D>& x, Support& s) const;
  /// \brief v^T phi(x) over a support.
  double dot(const Support& s, const double* v) const;
  /// \brief v^T phi(x) over a support, with its gradient v^T d phi / d x.
  double dot(const Support& s, const double* v, Vec<D>& gradient) const;
  /// \brief v += a phi(x) over a support.
  void axpy(const Support& s, double a, double* v) const;
  /// \brief Calls f(j, phi_j(x)) for every non-zero entry of phi(x) over a support.
  template <class F>
  void forEachActive(const Support& s, F&& f) const {
    const double norm = 1.0 / (1.0 - cutoff_);
    for (int r = 0; r < s.nRows; ++r) {
      const typename Support::Row& row = s.rows[static_cast<std::size_t>(r)];
      for (int l = 0; l < kBlockEdge; ++l) {
        const double p = row.a * s.fx[row.lane + l];
        if (p > cutoff_) f(row.first + l, (p - cutoff_) * norm);
      }
    }
  }

  /// \brief Allocates every block that the support of phi at one of `points` reaches, so that
  /// phi(x) is complete at each of them; returns the number of blocks added. Before allocating,
  /// checks with checkMemory that size() * bytesPerFeature still fits the memory budget (the
  /// caller's storage per feature, e.g. one weight), naming `what` in the message. Throws
  /// InvalidArgument naming the point when one is not finite or lies outside the lattice's range
  /// (BlockIndex::kLimit blocks from the origin).
  Eigen::Index allocate(const Eigen::Ref<const PointSet<D>>& points, double bytesPerFeature = 8,
                        const std::string& what = "sparse features");
  /// \brief Appends the given blocks in this order (as read back from a file); throws
  /// InvalidArgument on a block already present or out of range. Checks the memory budget as
  /// allocate() does.
  void addBlocks(const std::vector<Block>& blocks, double bytesPerFeature = 8,
                 const std::string& what = "sparse features");

  /// \brief The allocated blocks, in slot order.
  const std::vector<Block>& blocks() const { return blocks_; }
  /// \brief Slot of block `b`, -1 when it is not allocated.
  int slot(const Block& b) const;
  /// \brief Lattice coordinates of feature j.
  Node node(int j) const;
  /// \brief Centre of feature j (m).
  Vec<D> centre(int j) const;
  /// \brief Lattice coordinates of the node nearest to x (rounded), for any finite x in range.
  Node nearestNode(const Vec<D>& x) const;

  /// \brief Position of lattice node 0 (m).
  const Vec<D>& origin() const { return origin_; }
  /// \brief Node spacing (m).
  double spacing() const { return spacing_; }
  /// \brief Relative kernel value below which a feature is zero.
  double cutoff() const { return cutoff_; }
  /// \brief Support radius r_c (m).
  double radius() const { return radius_; }
  /// \brief Nodes of the support along one axis (at most).
  int supportSpan() const { return span_; }
  /// \brief Length (2D, m^2) or volume (3D, m^3) one block covers: (kBlockEdge spacing)^D.
  double blockMeasure() const;

 private:
  void init();
  void checkCapacity(double blocks, double bytesPerFeature, const std::string& what) const;

  Vec<D> origin_;
  double spacing_;
  double gamma_;
  double cutoff_;
  double radius_ = 0;
  int span_ = 0;       // nodes on one axis that can be within radius_ of a point
  int maxActive_ = 0;
  bool recurrence_ = true;  // per-axis factors by the Gaussian recurrence (see the .cpp)
  double ratioStep_ = 0;    // exp(-2 gamma spacing^2), the recurrence's step
  BlockIndex<D> index_;
  std::vector<Block> blocks_;
};

extern template class SparseFeatures<2>;
extern template class SparseFeatures<3>;

}  // namespace sfgmp
