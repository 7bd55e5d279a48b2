#pragma once
/// \file features.hpp
/// \brief Approximate RBF-kernel feature maps phi(x) for Hilbert maps (Ramos & Ott, RSS 2015).
///
/// Three approximations of k(x, x') = exp(-gamma ||x - x'||^2) (the paper's Eq. (3)):
///  - SparseFeatures: the RBF centred on a regular grid, cut off below a threshold, so that a query
///    touches only the few tens of features near it;
///  - RandomFourierFeatures (Rahimi & Recht 2008);
///  - NystromFeatures (Williams & Seeger 2001), inducing points by k-means or on a grid.
/// Each gives phi(x) and its Jacobian d phi / d x in closed form.

#include "sfgmp/option_table.hpp"
#include "sfgmp/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sfgmp {

/// \brief Which kernel approximation a FeatureMap is.
enum class FeatureKind : int { Sparse = 0, Fourier = 1, Nystrom = 2 };

/// \brief Names of FeatureKind values.
template <>
struct EnumNames<FeatureKind> {
  static constexpr std::array<std::pair<FeatureKind, const char*>, 3> values{
      {{FeatureKind::Sparse, "sparse"},
       {FeatureKind::Fourier, "fourier"},
       {FeatureKind::Nystrom, "nystrom"}}};
};

/// \brief "sparse", "fourier" or "nystrom".
std::string toString(FeatureKind kind);
/// \brief Parses "sparse", "fourier" or "nystrom"; throws InvalidArgument naming the value.
FeatureKind featureKindFromString(const std::string& name);

/// \brief The non-zero entries of phi(x) and, on request, their gradients d phi_j / d x.
///
/// Grow-only scratch: the vectors keep their capacity between evaluations, so reusing one row
/// for many queries allocates only on the first.
template <int D>
struct FeatureRow {
  int size = 0;                    ///< number of valid entries
  std::vector<int> index;          ///< feature indices j
  std::vector<double> value;       ///< phi_j(x)
  std::vector<Vec<D>> jacobian;    ///< d phi_j / d x (only when requested)

  /// \brief Makes room for n entries (grows only).
  void reserve(int n, bool withJacobian);
};

/// \brief A finite feature map phi : R^D -> R^M approximating an RBF kernel.
template <int D>
class FeatureMap {
 public:
  virtual ~FeatureMap() = default;

  /// \brief Which approximation this is.
  virtual FeatureKind kind() const = 0;
  /// \brief Number of features M.
  virtual int size() const = 0;
  /// \brief Upper bound on the number of non-zero entries of phi(x).
  virtual int maxActive() const = 0;
  /// \brief RBF parameter gamma of exp(-gamma ||x - x'||^2) (1/m^2).
  virtual double gamma() const = 0;
  /// \brief Characteristic length scale (m): the grid spacing for sparse features, else
  /// 1 / sqrt(2 gamma).
  virtual double lengthScale() const = 0;

  /// \brief Writes the non-zero entries of phi(x) (and d phi / d x when asked) into `row`.
  virtual void evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const = 0;

  /// \brief Maps trained weights w to query weights v with dot(v, x) = w^T phi(x).
  ///
  /// Identity except for Nystrom features, where v = N^T w folds the normalisation
  /// N = K_mm^{-1/2} into the weights so that a query costs O(M) instead of O(M^2).
  virtual void queryWeights(const Eigen::VectorXd& w, Eigen::VectorXd& v) const { v = w; }

  /// \brief w^T phi(x) from query weights v; writes w^T d phi / d x into *gradient when given.
  /// Allocates nothing.
  virtual double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const = 0;

  /// \brief A deep copy.
  virtual std::unique_ptr<FeatureMap> clone() const = 0;
};

/// \brief RBF features centred on the nodes of a regular grid, truncated below `cutoff`.
///
/// phi_j(x) = max(0, exp(-gamma ||x - c_j||^2) - cutoff) / (1 - cutoff): shifted so that it
/// is continuous where it vanishes, at radius r_c = sqrt(ln(1 / cutoff) / gamma). Node j has
/// integer coordinates (i_0, ..., i_{D-1}), c_j = origin + spacing * i, and
/// j = i_0 + n_0 (i_1 + n_1 i_2).
template <int D>
class SparseFeatures final : public FeatureMap<D> {
 public:
  /// \brief Grid covering `bounds` with nodes `spacing` apart (m).
  SparseFeatures(const Box<D>& bounds, double spacing, double gamma, double cutoff = 1e-3);
  /// \brief Grid with the given origin and node counts (as read back from a file).
  SparseFeatures(const Vec<D>& origin, const Eigen::Matrix<int, D, 1>& counts, double spacing,
                 double gamma, double cutoff);

  FeatureKind kind() const override { return FeatureKind::Sparse; }
  int size() const override { return size_; }
  int maxActive() const override { return maxActive_; }
  double gamma() const override { return gamma_; }
  double lengthScale() const override { return spacing_; }
  void evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const override;
  double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const override;
  std::unique_ptr<FeatureMap<D>> clone() const override;

  /// \brief Position of grid node 0 (m).
  const Vec<D>& origin() const { return origin_; }
  /// \brief Number of nodes along each axis.
  const Eigen::Matrix<int, D, 1>& counts() const { return counts_; }
  /// \brief Node spacing (m).
  double spacing() const { return spacing_; }
  /// \brief Relative kernel value below which a feature is zero.
  double cutoff() const { return cutoff_; }
  /// \brief Support radius r_c (m).
  double radius() const { return radius_; }
  /// \brief Centre of feature j (m).
  Vec<D> centre(int j) const;

 private:
  void init();

  Vec<D> origin_;
  Eigen::Matrix<int, D, 1> counts_;
  double spacing_;
  double gamma_;
  double cutoff_;
  double radius_ = 0;
  int reach_ = 0;  // nodes on each side of the query that can be within radius_
  int size_ = 0;
  int maxActive_ = 0;
};

/// \brief Random Fourier features phi_j(x) = sqrt(2 / M) cos(omega_j^T x + b_j),
/// omega_j ~ N(0, 2 gamma I), b_j ~ U[0, 2 pi) (Rahimi & Recht 2008).
template <int D>
class RandomFourierFeatures final : public FeatureMap<D> {
 public:
  /// \brief M features for exp(-gamma ||x - x'||^2), drawn with `seed`.
  RandomFourierFeatures(int components, double gamma, std::uint64_t seed);
  /// \brief Features with given frequencies (M x D) and phases (M), as read back from a file.
  RandomFourierFeatures(const PointSet<D>& omega, const Eigen::VectorXd& phase, double gamma);

  FeatureKind kind() const override { return FeatureKind::Fourier; }
  int size() const override { return static_cast<int>(phase_.size()); }
  int maxActive() const override { return size(); }
  double gamma() const override { return gamma_; }
  double lengthScale() const override;
  void evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const override;
  double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const override;
  std::unique_ptr<FeatureMap<D>> clone() const override;

  /// \brief Frequencies omega (M x D, 1/m).
  const PointSet<D>& omega() const { return omega_; }
  /// \brief Phases b (M, rad).
  const Eigen::VectorXd& phase() const { return phase_; }

 private:
  PointSet<D> omega_;
  Eigen::VectorXd phase_;
  double gamma_;
  double scale_;
};

/// \brief How Nystrom inducing points are chosen.
enum class NystromCentres : int { KMeans = 0, Grid = 1 };

/// \brief Names of NystromCentres values.
template <>
struct EnumNames<NystromCentres> {
  static constexpr std::array<std::pair<NystromCentres, const char*>, 3> values{
      {{NystromCentres::KMeans, "kmeans"},
       {NystromCentres::Grid, "grid"},
       {NystromCentres::KMeans, "k-means"}}};
};

/// \brief Nystrom features phi(x) = K_mm^{-1/2} k_m(x), k_m(x)_j = exp(-gamma ||x - c_j||^2).
template <int D>
class NystromFeatures final : public FeatureMap<D> {
 public:
  /// \brief Features on the given inducing points (M x D).
  NystromFeatures(const PointSet<D>& centres, double gamma);

  /// \brief Picks M inducing points from data: k-means (Lloyd, k-means++ seeding, on at most
  /// `maxSamples` points drawn with `seed`) or a regular grid over the data's bounding box.
  static PointSet<D> chooseCentres(const PointSet<D>& points, int components,
                                   NystromCentres method, std::uint64_t seed,
                                   int maxSamples = 20000);

  FeatureKind kind() const override { return FeatureKind::Nystrom; }
  int size() const override { return static_cast<int>(centres_.rows()); }
  int maxActive() const override { return size(); }
  double gamma() const override { return gamma_; }
  double lengthScale() const override;
  void evaluate(const Vec<D>& x, FeatureRow<D>& row, bool withJacobian) const override;
  void queryWeights(const Eigen::VectorXd& w, Eigen::VectorXd& v) const override;
  double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const override;
  std::unique_ptr<FeatureMap<D>> clone() const override;

  /// \brief Inducing points (M x D, m).
  const PointSet<D>& centres() const { return centres_; }
  /// \brief The normalisation N = K_mm^{-1/2} (pseudo-inverse square root, M x M).
  const Eigen::MatrixXd& normalisation() const { return normalisation_; }

 private:
  PointSet<D> centres_;
  double gamma_;
  Eigen::MatrixXd normalisation_;
};

extern template struct FeatureRow<2>;
extern template struct FeatureRow<3>;
extern template class SparseFeatures<2>;
extern template class SparseFeatures<3>;
extern template class RandomFourierFeatures<2>;
extern template class RandomFourierFeatures<3>;
extern template class NystromFeatures<2>;
extern template class NystromFeatures<3>;

}  // namespace sfgmp
