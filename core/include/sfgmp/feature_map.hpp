#pragma once
/// \file feature_map.hpp
/// \brief The interface of approximate RBF-kernel feature maps phi(x) for Hilbert maps
/// (Ramos & Ott, RSS 2015), and the sparse row they write into.

#include "sfgmp/option_table.hpp"
#include "sfgmp/types.hpp"

#include <Eigen/Core>

#include <cstddef>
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
  /// \brief Number of features M (for sparse features: those allocated so far).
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

  /// \brief True when queryWeights() is the identity (every map but Nystrom's), so that a map
  /// can query its trained weights directly instead of keeping a copy.
  virtual bool queryWeightsAreWeights() const { return true; }

  /// \brief Maps trained weights w to query weights v with dot(v, x) = w^T phi(x).
  ///
  /// Identity except for Nystrom features, where v = N^T w folds the normalisation
  /// N = K_mm^{-1/2} into the weights so that a query costs O(M) instead of O(M^2).
  virtual void queryWeights(const Eigen::VectorXd& w, Eigen::VectorXd& v) const { v = w; }

  /// \brief w^T phi(x) from query weights v; writes w^T d phi / d x into *gradient when given.
  /// Allocates nothing.
  virtual double dot(const Eigen::VectorXd& v, const Vec<D>& x, Vec<D>* gradient) const = 0;

  /// \brief Bytes the feature map holds (its parameters and index, not the weights).
  virtual std::size_t memoryBytes() const = 0;

  /// \brief A deep copy.
  virtual std::unique_ptr<FeatureMap> clone() const = 0;
};

extern template struct FeatureRow<2>;
extern template struct FeatureRow<3>;

}  // namespace sfgmp
