#pragma once
/// \file dataset.hpp
/// \brief Labelled occupancy observations, and how laser scans become them.

#include "sfgmp/option_table.hpp"
#include "sfgmp/types.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace sfgmp {

/// \brief Occupancy observations D = {x_i, y_i} (the paper's §III-A), with the scan each came from.
template <int D>
struct LabelledPoints {
  PointSet<D> points;       ///< N x D positions (m)
  Eigen::VectorXi labels;   ///< N labels: 1 occupied, 0 free
  Eigen::VectorXi scan;     ///< N scan indices (0-based, log order), -1 when not from a scan
  double resolution = 0;    ///< spacing of the grid the points were sampled on (m), e.g. an
                            ///< OctoMap's leaf size; 0 when they are not on a grid (scans)

  /// \brief Number of observations N.
  Eigen::Index size() const { return points.rows(); }
  /// \brief Resizes all three arrays to n rows (contents of kept rows preserved).
  void resize(Eigen::Index n);
  /// \brief Appends all observations of `other` (the resolution is kept when both agree or this
  /// set is empty, else it becomes 0).
  void append(const LabelledPoints& other);
  /// \brief The observations whose mask entry is true (same resolution).
  LabelledPoints select(const std::vector<bool>& mask) const;
  /// \brief Throws InvalidArgument when sizes disagree, a label is not 0/1, a coordinate is not
  /// finite or the resolution is negative; `what` names the data in the message.
  void validate(const char* what = "dataset") const;
  /// \brief Bounding box of the points (throws on an empty set).
  Box<D> bounds() const;
};

/// \brief One planar laser scan: a sensor pose and beams.
struct LaserScan {
  double x = 0, y = 0, theta = 0;  ///< sensor pose in the world (m, m, rad)
  std::vector<double> angles;      ///< beam angles relative to theta (rad)
  std::vector<double> ranges;      ///< measured ranges (m)
  double maxRange = 80.0;          ///< a range >= maxRange means "no return" (m)
  double timestamp = 0;            ///< s
};

/// \brief How scans are turned into labelled points (scansToPoints).
///
/// For each beam of range d (sensor at s, unit direction u):
///  - d > rangeLimit (and not a no-return beam): the beam is dropped;
///  - a return (d < maxRange): one occupied point at s + d u, and free points at
///    s + r u, r ~ U(0, d) i.i.d., their number max(1, floor(d * freePerMetre)) — with the default
///    freePerMetre = 0.5 this is the reference pipeline's max(1, floor(d / 2));
///  - no return (d >= maxRange): free points only, drawn the same way on (0, noReturnCutoff),
///    when noReturnCutoff > 0.
///  - surface free evidence, for a return (when surfaceFreeDepth > 0; off by default): more
///    free points over
///    the last min(surfaceFreeDepth, d - freeMargin) metres of the beam before the return,
///    stratified, one per surfaceFreeSpacing of depth across the surface: along the beam they
///    are surfaceFreeSpacing / sin(a) apart, a the angle between the beam and the surface, whose
///    direction is estimated from the hits of the neighbouring beams (the larger of the two
///    one-sided estimates; sin a = 1 when neither neighbour is a return; with
///    surfaceFreeIncidence false, sin a = 1 always).
/// Free points closer than `freeMargin` to the return are moved off it (r <= d - freeMargin),
/// so a free label never sits on the wall it saw.
///
/// Why the surface band. A return gives one occupied point, and all of a wall's occupied points
/// lie on its surface, whereas freePerMetre = 0.5 puts only ~0.17 free points per beam within
/// the support of the default features in front of it. A logistic fit then sets its 0.5 contour
/// where the smoothed free mass catches up with the occupied mass, in front of the wall:
/// bench/surface, on the Intel-Lab held-out beams, measured the walls of the reference sampling's
/// map a median 11 cm in front of the measured ranges (6 % of the beams within 5 cm; MRPT's 5 cm
/// grid from the same scans: 4 cm, 51 %). An occupancy grid has no such bias because it marks
/// every cell along the beam free up to the hit. The band does the same at the scale of the
/// map's kernel k(r) = exp(-gamma r^2): across a surface, one occupied point per beam smoothed by
/// k weighs k(0) = 1 at the surface; free points at a density of 1 / s per metre of depth in
/// front of it weigh (1 / s) int_0^inf k(t) dt = sqrt(pi / gamma) / (2 s). They balance, so
/// that the 0.5 contour sits at the surface, for s = sqrt(pi / gamma) / 2, and the band needs
/// to reach as deep as the features do, r_c = sqrt(ln(1 / cutoff) / gamma) (SparseFeatures).
/// For the default features (HilbertMapOptions: gamma 60 / m^2, cutoff 1e-3) these are
/// surfaceFreeSpacing = 0.1144 m, surfaceFreeDepth = 0.3393 m (surfaceBandFor). The
/// spacing counts depth across the surface because a beam at incidence a crosses a depth t in
/// t / sin(a) of its length: spaced along the beam, grazing beams would put 1 / sin(a) times
/// the balancing mass in front of the walls they graze and erode them. Measured (bench/surface,
/// same split): median -3 cm, 64 % within 5 cm, held-out AUC 0.981 (reference sampling 0.982,
/// the grid 0.954). A map fitted with other features should be trained with surfaceBandFor of
/// its own gamma and cutoff, or without the band: the global approximations (Fourier, Nystrom;
/// gamma 2) lose held-out AUC with the default features' band (Intel: Fourier 0.934 -> 0.921,
/// Nystrom 0.806 -> 0.693; with surfaceBandFor(2, 1e-3) 0.928 and 0.789).
///
/// Why it is off by default (surfaceFreeDepth = 0, the reference pipeline's sampling, Ramos &
/// Ott 2015; reference()). Balancing the masses puts p = 0.5 on each face of a wall, so a wall
/// thinner than the kernel, seen from both sides, keeps only a little above 0.5 between its
/// faces: on the Intel-Lab map fitted with the band, a wall that the reference sampling's map
/// holds at p = 0.96 is at p = 0.52, and SFGMP's default planning (bench_compare) routed
/// through it and failed two of the 24 pairs that it solves on the reference map. Turn the band
/// on (surfaceBandFor, `--surface-free-depth 0.3393`) where the walls' positions matter more
/// than thin walls' margins, e.g. for a disc robot's clearance in doors.
struct ScanSamplingOptions {
  double rangeLimit = 40.0;
  double freePerMetre = 0.5;
  double noReturnCutoff = 0.0;
  double freeMargin = 0.0;
  double surfaceFreeDepth = 0.0;
  double surfaceFreeSpacing = 0.1144;
  bool surfaceFreeIncidence = true;
  std::uint64_t seed = 0;

  /// \brief Throws InvalidArgument naming the first option out of range.
  void validate() const;
  /// \brief The reference pipeline's sampling (Ramos & Ott 2015): these defaults, explicitly
  /// without the surface band (surfaceFreeDepth = 0). The held-out test sets of the benchmarks
  /// use it, so that their AUCs stay comparable across sampling choices.
  static ScanSamplingOptions reference() {
    ScanSamplingOptions o;
    o.surfaceFreeDepth = 0;
    return o;
  }
  /// \brief These options with the surface band that balances a kernel exp(-gamma r^2) cut at
  /// `cutoff` (see the struct comment): surfaceFreeSpacing = sqrt(pi / gamma) / 2,
  /// surfaceFreeDepth = sqrt(ln(1 / cutoff) / gamma). Throws InvalidArgument naming gamma or
  /// cutoff when gamma <= 0 or cutoff is not in (0, 1).
  ScanSamplingOptions surfaceBandFor(double gamma, double cutoff) const;
};

/// \brief The fields of ScanSamplingOptions.
template <>
struct OptionTable<ScanSamplingOptions> {
  static constexpr const char* name = "ScanSamplingOptions";
  template <class V>
  static void visit(V&& v) {
    using O = ScanSamplingOptions;
    v(field("rangeLimit", &O::rangeLimit, "m", "drop returns farther than this").positive());
    v(field("freePerMetre", &O::freePerMetre, "1/m",
            "free samples per metre of beam (at least one per beam)")
          .nonNegative());
    v(field("noReturnCutoff", &O::noReturnCutoff, "m",
            "free points along no-return beams up to this range; 0: none")
          .nonNegative());
    v(field("freeMargin", &O::freeMargin, "m",
            "keep free samples at least this far before the return")
          .nonNegative());
    v(field("surfaceFreeDepth", &O::surfaceFreeDepth, "m",
            "extra free points over this length of each beam before its return; 0: none "
            "(the reference sampling); the band that balances a kernel: surfaceBandFor(gamma, "
            "cutoff), 0.3393 m for the default sparse features")
          .nonNegative());
    v(field("surfaceFreeSpacing", &O::surfaceFreeSpacing, "m",
            "one surface free point per this length of that band (the map's feature spacing)")
          .positive());
    v(field("surfaceFreeIncidence", &O::surfaceFreeIncidence, "",
            "space the band's points surfaceFreeSpacing apart across the surface (along the "
            "beam: divided by the sine of the incidence, from the neighbouring returns); false: "
            "along the beam"));
    v(field("seed", &O::seed, "", "seed of the free-point sampler"));
  }
};

inline void ScanSamplingOptions::validate() const { validateFields(*this); }

/// \brief Labelled points from scans (see ScanSamplingOptions); scan i gets scan id i.
/// Deterministic for a given seed. Throws InvalidArgument naming the scan on NaN or on
/// angles/ranges of different lengths.
LabelledPoints<2> scansToPoints(const std::vector<LaserScan>& scans,
                                const ScanSamplingOptions& options = {});

/// \brief Block hold-out: scan i is held out when floor(i / blockSize) mod every == every - 1.
bool isHeldOut(int scan, int blockSize, int every);

/// \brief Splits points by the scan they came from (isHeldOut); points without a scan train.
template <int D>
void splitByScanBlocks(const LabelledPoints<D>& all, int blockSize, int every,
                       LabelledPoints<D>& train, LabelledPoints<D>& test);

/// \brief Point hold-out, for observations without scans (OctoMap leaves, point files): the
/// observations are put in a seeded random order (Fisher-Yates driven by Rng(seed)) and the one
/// at position i of that order is held out when i mod every == every - 1, so exactly
/// floor(N / every) are held out. train and test keep the input order. Throws InvalidArgument
/// when every <= 0.
template <int D>
void splitEveryKth(const LabelledPoints<D>& all, int every, std::uint64_t seed,
                   LabelledPoints<D>& train, LabelledPoints<D>& test);

/// \brief Area (2D, m^2) or volume (3D, m^3) of the cells of edge `cell` (m), on the grid with a
/// corner at the origin, that hold at least one of `points`: a measure of the observed space.
template <int D>
double observedMeasure(const PointSet<D>& points, double cell);

extern template struct LabelledPoints<2>;
extern template struct LabelledPoints<3>;

}  // namespace sfgmp
