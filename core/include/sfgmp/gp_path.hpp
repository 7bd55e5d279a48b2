#pragma once
/// \file gp_path.hpp
/// \brief GP paths: a vector-valued Gaussian process xi(t) ~ GP(mu(t), K(t, t')), t in [0, 1],
/// output in R^D (the paper's §III-C-2), with the recursive model of Algorithm 1.
///
/// Kernel: K(t, t') = k(t, t') B with a stationary scalar kernel k(t, t') = variance g(t - t')
/// (squared exponential or Matérn 5/2) and a symmetric positive-definite coregionalisation B.
///
/// Representation of the mean. The mean is always
///   mu(t) = base(t) + sum_j kappa_j(t) beta_j,   beta_j in R^D,
/// where base(t) is the straight line start + t (goal - start) or the (frozen) mean of another
/// GPPath, and each term is either a value term kappa_j(t) = k(t, s_j) or a slope term
/// kappa_j(t) = d k(t, s) / d s at s = s_j (from derivative observations). Conditioning
/// (condition(), Eq. (10)) with the current mean as prior mean adds one term per observation:
/// the posterior mean becomes the next prior mean, xi_{n+1} ~ GP(xi_n, K) (Algorithm 1).
/// Value, first and second derivative of the mean are closed form (kernel derivatives).
///
/// Bounded cost (compaction). When the number of terms would exceed `maxTerms`, the terms are
/// replaced by value terms on a fixed support grid of `supportSize` times uniform in [0, 1]
/// (ends included), fitted by least squares (QR, no ridge by default) to the old sum on a check
/// grid of 4 (supportSize - 1) + 1 uniform times. Compaction runs before the new observations
/// are added, so the observations of the same condition() call (e.g. start and goal) hold
/// exactly as after any conditioning. Its error, the max over the check grid of
/// ||old(t) - new(t)|| (m), is recorded (lastCompactionError(), maxCompactionError()); the
/// automatic support spacing (l / 4 for SE, l / 16 for Matérn 5/2, whose error falls like
/// spacing^5) keeps it far below a millimetre (bench/planning/README.md). Memory and the cost of
/// one evaluation stay O(maxTerms) however many iterations run.
///
/// Variance. variance(t) is the posterior covariance of xi(t) given the observations of the
/// latest condition() call under the prior K (the recursive model restarts from K at every
/// step); before any conditioning it is the prior k(t, t) B.

#include "sfgmp/option_table.hpp"
#include "sfgmp/types.hpp"

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sfgmp {

/// \brief The scalar stationary kernel family of a GP path.
enum class KernelType : int { SquaredExponential = 0, Matern52 = 1 };

/// \brief Names of KernelType values.
template <>
struct EnumNames<KernelType> {
  static constexpr std::array<std::pair<KernelType, const char*>, 5> values{
      {{KernelType::SquaredExponential, "se"},
       {KernelType::Matern52, "matern52"},
       {KernelType::SquaredExponential, "squared_exponential"},
       {KernelType::SquaredExponential, "rbf"},
       {KernelType::Matern52, "matern"}}};
};

/// \brief "se" or "matern52".
std::string toString(KernelType type);
/// \brief Parses "se" / "squared_exponential" or "matern52" / "matern"; throws InvalidArgument.
KernelType kernelTypeFromString(const std::string& name);

/// \brief Scalar kernel k(t, t') = variance g(t - t') over path time t in [0, 1].
/// Fields: OptionTable<PathKernel>.
struct PathKernel {
  KernelType type = KernelType::SquaredExponential;
  double lengthScale = 0.1;
  double variance = 1.0;

  /// \brief k(t, s).
  double operator()(double t, double s) const;
  /// \brief g and its derivatives with respect to r at r = t - s: out[k] = variance g^(k)(r),
  /// k = 0..4 (SE: g = exp(-r^2 / (2 l^2)); Matérn 5/2: g = (1 + a|r| + a^2 r^2 / 3) exp(-a|r|),
  /// a = sqrt(5) / l).
  void derivatives(double r, double out[5]) const;
  /// \brief Throws InvalidArgument naming the first field out of range.
  void validate() const;
};

/// \brief The fields of PathKernel.
template <>
struct OptionTable<PathKernel> {
  static constexpr const char* name = "PathKernel";
  template <class V>
  static void visit(V&& v) {
    v(field("type", &PathKernel::type, "", "kernel family: se or matern52"));
    v(field("lengthScale", &PathKernel::lengthScale, "",
            "length scale l in path-time units (t in [0, 1])")
          .positive());
    v(field("variance", &PathKernel::variance, "m^2", "signal variance").positive());
  }
};

/// \brief One observation (t, xi(t)) or (t, xi'(t)) for GP conditioning (Eq. (10)).
template <int D>
struct PathObservation {
  double t = 0;                  ///< path time in [0, 1]
  Vec<D> value = Vec<D>::Zero();  ///< observed xi(t) (m), or xi'(t) (m per unit t) if derivative
  double noise = 1e-6;           ///< observation noise variance (m^2, or (m/unit t)^2)
  bool derivative = false;       ///< true: observes the first derivative d xi / dt
};

/// \brief Options of a GP path: kernel, coregionalisation and the compaction scheme
/// (fields: OptionTable<GPPathOptions<D>>).
template <int D>
struct GPPathOptions {
  PathKernel kernel;
  Eigen::Matrix<double, D, D> coregionalisation = Eigen::Matrix<double, D, D>::Identity();
  int maxTerms = 0;
  int supportSize = 0;
  double compactionRidge = 0.0;

  /// \brief Throws InvalidArgument naming the first field out of range (B not SPD included).
  void validate() const;
  /// \brief The support size actually used (resolves 0).
  int resolvedSupportSize() const;
  /// \brief The term cap actually used (resolves 0).
  int resolvedMaxTerms() const;
};

/// \brief The fields of GPPathOptions.
template <int D>
struct OptionTable<GPPathOptions<D>> {
  static constexpr const char* name = "GPPathOptions";
  template <class V>
  static void visit(V&& v) {
    using O = GPPathOptions<D>;
    v(field("kernel", &O::kernel, "", "scalar kernel k of K = k B"));
    v(field("coregionalisation", &O::coregionalisation, "",
            "coregionalisation B (D x D, symmetric positive definite)"));
    v(field("maxTerms", &O::maxTerms, "",
            "compaction triggers when the mean's terms would exceed this; "
            "0: max(200, 2 x support size)")
          .atLeast(1)
          .orZero());
    v(field("supportSize", &O::supportSize, "",
            "support grid of the compacted mean; 0: ceil(4 / lengthScale) + 1 (SE), "
            "ceil(16 / lengthScale) + 1 (Matern 5/2)")
          .atLeast(2)
          .orZero());
    v(field("compactionRidge", &O::compactionRidge, "",
            "relative ridge of the compaction least squares (0: none)")
          .nonNegative());
  }
};

/// \brief A vector-valued GP path xi : [0, 1] -> R^D (see the file comment for the scheme).
template <int D>
class GPPath {
 public:
  using Point = Vec<D>;
  using Matrix = Eigen::Matrix<double, D, D>;

  /// \brief The zero path (start = goal = 0) with default options.
  GPPath();
  /// \brief Prior mean the straight line start + t (goal - start) (Algorithm 1, no initial path).
  GPPath(const Point& start, const Point& goal, const GPPathOptions<D>& options = {});
  /// \brief Prior mean the (frozen copy of the) mean of `prior`; the new path has `options`.
  static GPPath withPriorMean(const GPPath& prior, const GPPathOptions<D>& options);
  /// \brief A smooth path through the vertices of `polyline` (N x D, N >= 2): the straight line
  /// from the first to the last vertex conditioned on every vertex at its normalised arc
  /// length, with noise variance `noise` (m^2); the ends are held with noise 1e-10.
  /// Throws InvalidArgument on fewer than two rows, non-finite values or zero length.
  static GPPath fromPolyline(const PointSet<D>& polyline, const GPPathOptions<D>& options = {},
                             double noise = 1e-4);

  /// \brief Conditions the GP (prior mean: the current mean, kernel K) on the observations and
  /// makes the posterior mean the new mean (Eq. (10); Algorithm 1's recursion). Compacts first
  /// when needed. Throws InvalidArgument on t outside [0, 1], non-finite values or noise < 0.
  void condition(const std::vector<PathObservation<D>>& observations);
  /// \brief condition() with the current mean (its derivative for derivative observations) at
  /// each observation supplied by the caller, who has usually just evaluated it; recomputed
  /// when a compaction runs first. Throws InvalidArgument when the sizes differ.
  void condition(const std::vector<PathObservation<D>>& observations,
                 const std::vector<Point>& priorAtObservations);

  /// \brief Mean xi(t).
  Point operator()(double t) const;
  /// \brief Mean and, when the pointers are non-null, its first and second derivatives in t.
  void evaluate(double t, Point* value, Point* d1 = nullptr, Point* d2 = nullptr) const;
  /// \brief Mean at every t(i) into row i of `value` (caller storage, N x D; no allocation).
  void evaluateBatch(const Eigen::Ref<const Eigen::VectorXd>& t,
                     Eigen::Ref<PointSet<D>> value) const;
  /// \brief Mean and its first and second derivatives at every t(i) (caller storage, N x D).
  void evaluateBatch(const Eigen::Ref<const Eigen::VectorXd>& t, Eigen::Ref<PointSet<D>> value,
                     Eigen::Ref<PointSet<D>> d1, Eigen::Ref<PointSet<D>> d2) const;
  /// \brief Adds the contribution of terms firstTerm, firstTerm + 1, ... to `value` (and to
  /// `d1`, `d2` when non-null) at every t(i): with the term count read before a condition()
  /// that did not compact (compactions() unchanged), this updates cached samples of the path
  /// incrementally in O(new terms).
  void accumulateTerms(const Eigen::Ref<const Eigen::VectorXd>& t, int firstTerm,
                       Eigen::Ref<PointSet<D>> value, PointSet<D>* d1 = nullptr,
                       PointSet<D>* d2 = nullptr) const;
  /// \brief n points at t = i / (n - 1), i = 0..n-1 (n >= 2).
  PointSet<D> polyline(int n) const;

  /// \brief Posterior covariance of xi(t) given the latest condition() call (D x D).
  Matrix variance(double t) const;

  /// \brief U_dyn = 1/2 int_0^1 ||xi'(t)||^2 dt (Eq. (6)), trapezoid rule on n uniform samples.
  double dynamicsCost(int n = 201) const;
  /// \brief Length of the polyline of n uniform samples (m).
  double length(int n = 201) const;

  /// \brief Number of terms sum_j kappa_j(t) beta_j in the mean (evaluation cost).
  int numTerms() const { return static_cast<int>(times_.size()); }
  /// \brief Number of compactions so far.
  int compactions() const { return compactions_; }
  /// \brief Error of the latest compaction (max over the check grid, m); 0 if none.
  double lastCompactionError() const { return lastCompactionError_; }
  /// \brief Largest compaction error so far (m).
  double maxCompactionError() const { return maxCompactionError_; }
  /// \brief The options.
  const GPPathOptions<D>& options() const { return options_; }

 private:
  void baseEvaluate(double t, Point* value, Point* d1, Point* d2) const;
  void addTerms(double t, int first, Point* value, Point* d1, Point* d2) const;
  void pushTerm(double time, bool slope, const Point& beta);
  void compact();
  void fillGram(const double* times, const std::uint8_t* slope, int m,
                Eigen::MatrixXd& gram) const;
  void conditionImpl(const std::vector<PathObservation<D>>& observations,
                     const std::vector<Point>* prior);
  void initSupport();

  GPPathOptions<D> options_;
  Point start_ = Point::Zero();  // base line (when prior_ is empty)
  Point goal_ = Point::Zero();
  std::shared_ptr<const GPPath> prior_;  // frozen prior mean, when given
  // Eigen-decomposition of B = Q diag(lambda) Q^T: outputs decouple in B's eigenbasis.
  Matrix eigenvectors_ = Matrix::Identity();
  Point eigenvalues_ = Point::Ones();
  // Terms of the mean (flat arrays, evaluated in fixed-size vectorised chunks).
  std::vector<double> times_;
  std::vector<double> slope_;  // 1: slope term d k(t, s)/ds, 0: value term k(t, s)
  std::vector<double> beta_;   // D coefficients per term
  int slopeTerms_ = 0;
  // Latest conditioning, for variance(): its observation times, kinds and noise.
  std::vector<double> lastTimes_;
  std::vector<std::uint8_t> lastSlope_;
  std::vector<double> lastNoise_;
  // Compaction: support grid, check grid and the factor of (Phi^T Phi + ridge I).
  std::vector<double> support_;
  Eigen::VectorXd checkTimes_;
  Eigen::MatrixXd checkBasis_;  // Phi: check x support
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> compactionFactor_;  // of [Phi; sqrt(ridge) I]
  PointSet<D> compactedCheck_;  // check-grid values of the first cachedTerms_ terms
  int cachedTerms_ = 0;
  int compactions_ = 0;
  double lastCompactionError_ = 0;
  double maxCompactionError_ = 0;
  // Grow-only scratch of condition().
  Eigen::MatrixXd gram_;
  Eigen::MatrixXd work_;
  Eigen::MatrixXd residual_;
  Eigen::MatrixXd alpha_;
};

extern template struct GPPathOptions<2>;
extern template struct GPPathOptions<3>;
extern template class GPPath<2>;
extern template class GPPath<3>;

}  // namespace sfgmp
