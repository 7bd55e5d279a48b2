/// \file global_planner.cpp
/// \brief The global stage: the lattice of an occupancy field (footprint, components, islands and
/// their rays), A* over (node, homotopy word), corridor simplification, the lattice cache.

#include "sfgmp/global_planner.hpp"

#include "sfgmp/memory_budget.hpp"
#include "sfgmp/path_metrics.hpp"

#include "planner_common.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <list>
#include <queue>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace sfgmp {

void GlobalPlannerOptions::validate() const {
  validateFields(*this);
  if (maxNodes > 0 && maxNodes < 16)
    throw InvalidArgument("GlobalPlannerOptions::maxNodes must be 0 (automatic) or >= 16, got " +
                          std::to_string(maxNodes));
}

std::int64_t GlobalPlannerOptions::resolvedMaxNodes(int dim) const {
  if (maxNodes > 0) return maxNodes;
  return dim == 3 ? std::int64_t(1) << 22 : std::int64_t(1) << 25;
}

namespace detail {

using Index = std::int64_t;

/// What identifies a lattice besides the field revision.
template <int D>
struct LatticeKey {
  std::uint64_t revision = 0;
  double cellSize = 0, threshold = 0, fillRadius = 0, minObstacleSize = 0;
  std::int64_t maxNodes = 0;
  std::vector<std::array<int, D>> bodyOffsets;  // with multiplicity, in body-point order
  // The sampled field is the base of a FootprintField: its body, as unique offsets (max first).
  std::vector<std::array<int, D>> footprintOffsets;
  bool sameShape(const LatticeKey& o) const {
    return cellSize == o.cellSize && threshold == o.threshold && fillRadius == o.fillRadius &&
           minObstacleSize == o.minObstacleSize && maxNodes == o.maxNodes &&
           bodyOffsets == o.bodyOffsets && footprintOffsets == o.footprintOffsets;
  }
  bool operator==(const LatticeKey& o) const { return revision == o.revision && sameShape(o); }
};

/// The lattice of a field: per node the footprint's mean occupancy (the cost's c), its maximum
/// (validity, and the interpolated validity of continuous points) and the component label.
template <int D>
class Lattice {
 public:
  using Offset = std::array<int, D>;

  LatticeKey<D> key;
  Vec<D> origin = Vec<D>::Zero();
  double h = 0;
  std::array<int, D> n{};
  std::array<Index, D> stride{};
  Index size = 0;
  std::vector<float> sampled;     // p of the sampled base field (only with a footprint base)
  std::vector<float> occupancy;   // the planned-on field at the node (reference point)
  std::vector<float> cost;        // c: mean over the body points of p
  std::vector<float> worst;       // max over the footprint of p (1 where the disc is not free)
  std::vector<std::int32_t> component;  // valid nodes: component id; invalid: -1
  int components = 0;
  // 2D rays: per lattice column, the (row of the ray's foot, island id) of its islands by id.
  std::vector<std::vector<std::pair<int, int>>> rays;
  int islands = 0;
  double buildSeconds = 0;

  bool valid(Index i) const { return component[static_cast<std::size_t>(i)] >= 0; }
  double threshold() const { return key.threshold; }

  std::array<int, D> coords(Index i) const {
    std::array<int, D> c{};
    for (int k = 0; k < D; ++k) {
      c[k] = static_cast<int>(i % n[k]);
      i /= n[k];
    }
    return c;
  }
  Index index(const std::array<int, D>& c) const {
    Index i = 0;
    for (int k = D - 1; k >= 0; --k) i = i * n[k] + c[k];
    return i;
  }
  bool inside(const std::array<int, D>& c) const {
    for (int k = 0; k < D; ++k)
      if (c[k] < 0 || c[k] >= n[k]) return false;
    return true;
  }
  Vec<D> point(const std::array<int, D>& c) const {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = origin[k] + h * c[k];
    return x;
  }
  Vec<D> point(Index i) const { return point(coords(i)); }

  /// Multilinear interpolation of a node array at x (clamped to the lattice).
  double interpolate(const std::vector<float>& values, const Vec<D>& x) const {
    std::array<int, D> base{};
    std::array<double, D> frac{};
    for (int k = 0; k < D; ++k) {
      const double u = std::clamp((x[k] - origin[k]) / h, 0.0, static_cast<double>(n[k] - 1));
      base[k] = std::min(static_cast<int>(std::floor(u)), n[k] - 2 < 0 ? 0 : n[k] - 2);
      frac[k] = u - base[k];
    }
    double sum = 0;
    for (int corner = 0; corner < (1 << D); ++corner) {
      double w = 1;
      std::array<int, D> c = base;
      for (int k = 0; k < D; ++k) {
        const bool up = (corner >> k) & 1;
        c[k] = std::min(c[k] + (up ? 1 : 0), n[k] - 1);
        w *= up ? frac[k] : 1.0 - frac[k];
      }
      if (w > 0) sum += w * values[static_cast<std::size_t>(index(c))];
    }
    return sum;
  }

  /// A continuous point is free when the interpolated footprint occupancy is below P_valid.
  bool freeAt(const Vec<D>& x) const { return interpolate(worst, x) < key.threshold; }

  std::size_t bytes() const {
    std::size_t b = sampled.capacity() * sizeof(float) +
                    occupancy.capacity() * sizeof(float) + cost.capacity() * sizeof(float) +
                    worst.capacity() * sizeof(float) +
                    component.capacity() * sizeof(std::int32_t);
    for (const auto& r : rays) b += r.capacity() * sizeof(std::pair<int, int>) + sizeof(r);
    return b + sizeof(*this);
  }

  LatticeInfo info() const {
    LatticeInfo i;
    i.cellSize = h;
    i.nodes = size;
    i.validNodes = std::count_if(component.begin(), component.end(),
                                 [](std::int32_t c) { return c >= 0; });
    i.components = components;
    i.islands = islands;
    i.buildSeconds = buildSeconds;
    i.bytes = bytes();
    i.revision = key.revision;
    return i;
  }
};

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The neighbour offsets (8 in 2D, 26 in 3D) with their lengths (in cells) and the offsets of
/// the cell corners a move must not cut (every node of the unit cell between its two ends).
template <int D>
struct Moves {
  struct Move {
    std::array<int, D> offset{};
    double length = 0;
    std::vector<std::array<int, D>> corners;  // partial offsets, both ends excluded
  };
  std::vector<Move> moves;
  Moves() {
    const int total = D == 2 ? 9 : 27;
    for (int m = 0; m < total; ++m) {
      Move mv;
      int t = m, nonZero = 0;
      for (int k = 0; k < D; ++k) {
        mv.offset[k] = t % 3 - 1;
        t /= 3;
        nonZero += mv.offset[k] != 0;
      }
      if (nonZero == 0) continue;
      mv.length = std::sqrt(static_cast<double>(nonZero));
      for (int mask = 1; mask < (1 << D) - 1 + 1; ++mask) {
        std::array<int, D> c{};
        bool sub = true, proper = false, empty = true;
        for (int k = 0; k < D; ++k) {
          const bool take = (mask >> k) & 1;
          if (take && mv.offset[k] == 0) sub = false;
          c[k] = take ? mv.offset[k] : 0;
          if (take) empty = false;
          if (!take && mv.offset[k] != 0) proper = true;
        }
        if (sub && proper && !empty) mv.corners.push_back(c);
      }
      moves.push_back(mv);
    }
  }
};

template <int D>
const Moves<D>& moves() {
  static const Moves<D> m;
  return m;
}

/// The nodes of the box [lo, hi) of lattice coordinates, numbered with the first axis fastest.
template <int D>
struct SubBox {
  std::array<int, D> lo{}, ext{};
  Index count = 1;
  SubBox(const std::array<int, D>& low, const std::array<int, D>& high) : lo(low) {
    for (int k = 0; k < D; ++k) {
      ext[k] = std::max(0, high[k] - low[k]);
      count *= ext[k];
    }
  }
  std::array<int, D> at(Index j) const {
    std::array<int, D> c{};
    for (int k = 0; k < D; ++k) {
      c[k] = lo[k] + static_cast<int>(j % ext[k]);
      j /= ext[k];
    }
    return c;
  }
};

/// Exact squared Euclidean distance transform (in cells) along one axis of a sub-box: the lower
/// envelope of parabolas (Felzenszwalb & Huttenlocher, "Distance transforms of sampled
/// functions", 2012), applied axis by axis.
void distanceTransform1D(const double* f, double* d, int n, std::vector<int>& v,
                         std::vector<double>& z) {
  const double inf = std::numeric_limits<double>::infinity();
  v.assign(static_cast<std::size_t>(n), 0);
  z.assign(static_cast<std::size_t>(n) + 1, 0);
  int k = -1;  // index of the rightmost parabola of the envelope
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;  // no parabola rooted here
    double s = -inf;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;  // parabola p is hidden by q
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -inf : s;
    z[static_cast<std::size_t>(k) + 1] = inf;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q] = inf;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[q] = double(q - p) * (q - p) + f[p];
  }
}

/// Marks invalid (worst = 1) every node of [lo, hi) within `radius` cells of a node whose
/// occupancy is >= threshold, using the squared distance transform of the sub-box [elo, ehi)
/// (which must contain [lo, hi) grown by the radius; nodes outside the lattice count as
/// occupied).
template <int D>
void applyDiscFootprint(Lattice<D>& L, const std::array<int, D>& lo, const std::array<int, D>& hi,
                        double radiusCells) {
  const int grow = static_cast<int>(std::ceil(radiusCells)) + 1;
  std::array<int, D> elo{}, ehi{};
  for (int k = 0; k < D; ++k) {
    elo[k] = lo[k] - grow;
    ehi[k] = hi[k] + grow;
  }
  const SubBox<D> box(elo, ehi);
  const auto at = [](Index i) { return static_cast<std::size_t>(i); };
  std::vector<double> f(at(box.count));
  const double inf = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < box.count; ++i) {
    const std::array<int, D> c = box.at(i);
    const bool occupied = !L.inside(c) || L.occupancy[at(L.index(c))] >= L.threshold();
    f[at(i)] = occupied ? 0.0 : inf;
  }
  std::vector<double> line, out;
  std::vector<int> v;
  std::vector<double> z;
  Index stride = 1;
  for (int axis = 0; axis < D; ++axis) {
    const int len = box.ext[axis];
    line.resize(static_cast<std::size_t>(len));
    out.resize(static_cast<std::size_t>(len));
    for (Index base = 0; base < box.count; ++base) {
      // base runs over the first element of every line along `axis`.
      if ((base / stride) % len != 0) continue;
      for (int q = 0; q < len; ++q) line[at(q)] = f[at(base + q * stride)];
      distanceTransform1D(line.data(), out.data(), len, v, z);
      for (int q = 0; q < len; ++q) f[at(base + q * stride)] = out[at(q)];
    }
    stride *= len;
  }
  const double r2 = radiusCells * radiusCells;
  for (Index i = 0; i < box.count; ++i) {
    const std::array<int, D> c = box.at(i);
    bool in = true;
    for (int k = 0; k < D; ++k) in = in && c[k] >= lo[k] && c[k] < hi[k];
    if (in && f[at(i)] <= r2) L.worst[at(L.index(c))] = 1.0f;
  }
}

/// Queries the sampled field at the nodes of [lo, hi): into `sampled` when it is a footprint's
/// base (footprintMax then makes `occupancy`), else into `occupancy`.
template <int D>
void queryOccupancy(Lattice<D>& L, const OccupancyField<D>& field, const std::array<int, D>& lo,
                    const std::array<int, D>& hi) {
  std::vector<float>& target = L.key.footprintOffsets.empty() ? L.occupancy : L.sampled;
  const SubBox<D> box(lo, hi);
  const Index count = box.count;
  const Index chunk = 1 << 16;
  PointSet<D> x(std::min(chunk, std::max<Index>(count, 1)), D);
  Eigen::VectorXd p(x.rows());
  std::vector<Index> ids(static_cast<std::size_t>(x.rows()));
  for (Index first = 0; first < count; first += chunk) {
    const Index m = std::min(chunk, count - first);
    for (Index j = 0; j < m; ++j) {
      const std::array<int, D> c = box.at(first + j);
      x.row(j) = L.point(c).transpose();
      ids[static_cast<std::size_t>(j)] = L.index(c);
    }
    field.occupancyBatch(x.topRows(m), p.head(m));
    for (Index j = 0; j < m; ++j) {
      const double v = p[j];
      target[static_cast<std::size_t>(ids[static_cast<std::size_t>(j)])] =
          std::isfinite(v) ? static_cast<float>(v) : 1.0f;
    }
  }
}

/// occupancy = max over the footprint offsets of the sampled base, on [lo, hi) (a
/// FootprintField at the nodes, its body rounded to the lattice).
template <int D>
void footprintMax(Lattice<D>& L, const std::array<int, D>& lo, const std::array<int, D>& hi) {
  if (L.key.footprintOffsets.empty()) return;
  const SubBox<D> box(lo, hi);
  const Index count = box.count;
#pragma omp parallel for schedule(static) if (count > 4096)
  for (Index j = 0; j < count; ++j) {
    const std::array<int, D> c = box.at(j);
    float q = 0;
    for (const auto& o : L.key.footprintOffsets) {
      std::array<int, D> r{};
      for (int k = 0; k < D; ++k) r[k] = c[k] + o[k];
      q = std::max(q, L.inside(r) ? L.sampled[static_cast<std::size_t>(L.index(r))] : 1.0f);
    }
    L.occupancy[static_cast<std::size_t>(L.index(c))] = q;
  }
}

template <int D>
void footprintValues(Lattice<D>& L, const std::array<int, D>& lo, const std::array<int, D>& hi) {
  const auto& body = L.key.bodyOffsets;
  std::vector<std::array<int, D>> unique = body;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  const SubBox<D> box(lo, hi);
  const Index count = box.count;
  const double inv = 1.0 / static_cast<double>(body.size());
#pragma omp parallel for schedule(static) if (count > 4096)
  for (Index j = 0; j < count; ++j) {
    const std::array<int, D> c = box.at(j);
    auto at = [&](const std::array<int, D>& o) {
      std::array<int, D> q{};
      for (int k = 0; k < D; ++k) q[k] = c[k] + o[k];
      return L.inside(q) ? static_cast<double>(L.occupancy[static_cast<std::size_t>(L.index(q))])
                         : 1.0;  // outside the lattice: unknown, never free
    };
    double mean = 0, maxP = 0;
    for (const auto& o : body) mean += at(o);
    for (const auto& o : unique) maxP = std::max(maxP, at(o));
    bool border = false;
    for (int k = 0; k < D; ++k) border = border || c[k] == 0 || c[k] == L.n[k] - 1;
    const auto i = static_cast<std::size_t>(L.index(c));
    L.cost[i] = static_cast<float>(mean * inv);
    // Border nodes are never free: the outside of the bounds is unknown, and the search can
    // then step to any neighbour of a valid node without a bounds check.
    L.worst[i] = border ? 1.0f : static_cast<float>(maxP);
  }
}

/// Component labels of the valid nodes under the move rule, and (2D) the islands and their rays.
template <int D>
void labelComponents(Lattice<D>& L, double minObstacleSize) {
  const auto& mv = moves<D>().moves;
  const auto thr = static_cast<float>(L.threshold());
  L.component.assign(static_cast<std::size_t>(L.size), -1);
  std::vector<char> free(static_cast<std::size_t>(L.size));
  for (Index i = 0; i < L.size; ++i) free[static_cast<std::size_t>(i)] = L.worst[static_cast<std::size_t>(i)] < thr;
  auto freeAt = [&](const std::array<int, D>& c) {
    return L.inside(c) && free[static_cast<std::size_t>(L.index(c))];
  };
  std::vector<Index> queue;
  int next = 0;
  for (Index s = 0; s < L.size; ++s) {
    if (!free[static_cast<std::size_t>(s)] || L.component[static_cast<std::size_t>(s)] >= 0) continue;
    queue.assign(1, s);
    L.component[static_cast<std::size_t>(s)] = next;
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const auto c = L.coords(queue[qi]);
      for (const auto& m : mv) {
        std::array<int, D> q{};
        for (int k = 0; k < D; ++k) q[k] = c[k] + m.offset[k];
        if (!freeAt(q)) continue;
        const Index qi2 = L.index(q);
        if (L.component[static_cast<std::size_t>(qi2)] >= 0) continue;
        bool ok = true;
        for (const auto& corner : m.corners) {
          std::array<int, D> r{};
          for (int k = 0; k < D; ++k) r[k] = c[k] + corner[k];
          if (!freeAt(r)) {
            ok = false;
            break;
          }
        }
        if (!ok) continue;
        L.component[static_cast<std::size_t>(qi2)] = next;
        queue.push_back(qi2);
      }
    }
    ++next;
  }
  L.components = next;

  L.rays.clear();
  L.islands = 0;
  if constexpr (D == 2) {
    // Obstacles: 8-connected components of invalid nodes (the dual of the move rule).
    L.rays.assign(static_cast<std::size_t>(L.n[0]), {});
    std::vector<std::int32_t> label(static_cast<std::size_t>(L.size), -1);
    int obstacles = 0;
    for (Index s = 0; s < L.size; ++s) {
      if (free[static_cast<std::size_t>(s)] || label[static_cast<std::size_t>(s)] >= 0) continue;
      // s is the first node of its obstacle in scan order: lowest row, then lowest column; the
      // ray rises from it.
      queue.assign(1, s);
      label[static_cast<std::size_t>(s)] = obstacles;
      bool border = false;
      std::array<int, 2> lo = L.coords(s), hi = lo;
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const auto c = L.coords(queue[qi]);
        for (int k = 0; k < 2; ++k) {
          lo[k] = std::min(lo[k], c[k]);
          hi[k] = std::max(hi[k], c[k]);
          if (c[k] == 0 || c[k] == L.n[k] - 1) border = true;
        }
        for (const auto& m : mv) {
          const std::array<int, 2> q = {c[0] + m.offset[0], c[1] + m.offset[1]};
          if (!L.inside(q)) continue;
          const Index j = L.index(q);
          if (free[static_cast<std::size_t>(j)] || label[static_cast<std::size_t>(j)] >= 0) continue;
          label[static_cast<std::size_t>(j)] = obstacles;
          queue.push_back(j);
        }
      }
      ++obstacles;
      const double diag = L.h * std::hypot(hi[0] - lo[0] + 1.0, hi[1] - lo[1] + 1.0);
      if (border || diag < minObstacleSize) continue;
      const auto foot = L.coords(s);
      L.rays[static_cast<std::size_t>(foot[0])].push_back({foot[1], L.islands});
      ++L.islands;
    }
  }
}

template <int D>
std::shared_ptr<Lattice<D>> buildLattice(const OccupancyField<D>& field, const LatticeKey<D>& key) {
  const auto t0 = Clock::now();
  auto L = std::make_shared<Lattice<D>>();
  L->key = key;
  const Box<D> b = field.bounds();
  L->origin = b.lo;
  L->h = key.cellSize;
  // Coarsen to the node cap (key.cellSize already is; see GlobalPlanner::latticeFor).
  Index size = 1;
  for (int k = 0; k < D; ++k) {
    L->n[k] = std::max(2, static_cast<int>(std::floor(b.size()[k] / L->h + 1e-9)) + 1);
    size *= L->n[k];
  }
  checkMemory(static_cast<double>(size),
              16.0 + (key.fillRadius > 0 ? 8.0 : 0.0) + (key.footprintOffsets.empty() ? 0.0 : 4.0),
              "global stage lattice (" + std::to_string(size) + " nodes at " +
                  std::to_string(L->h) + " m)");
  L->size = size;
  Index s = 1;
  for (int k = 0; k < D; ++k) {
    L->stride[k] = s;
    s *= L->n[k];
  }
  if (!key.footprintOffsets.empty()) L->sampled.assign(static_cast<std::size_t>(size), 1.0f);
  L->occupancy.assign(static_cast<std::size_t>(size), 1.0f);
  L->cost.assign(static_cast<std::size_t>(size), 1.0f);
  L->worst.assign(static_cast<std::size_t>(size), 1.0f);
  std::array<int, D> lo{}, hi = L->n;
  queryOccupancy<D>(*L, field, lo, hi);
  footprintMax<D>(*L, lo, hi);
  footprintValues<D>(*L, lo, hi);
  if (key.fillRadius > 0) applyDiscFootprint<D>(*L, lo, hi, key.fillRadius / L->h);
  labelComponents<D>(*L, key.minObstacleSize);
  L->buildSeconds = since(t0);
  return L;
}

/// A process-wide cache of the most recently used lattices.
template <int D>
class LatticeCache {
 public:
  static LatticeCache& instance() {
    static LatticeCache c;
    return c;
  }
  std::shared_ptr<const Lattice<D>> find(const LatticeKey<D>& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if ((*it)->key == key) {
        auto hit = *it;
        entries_.erase(it);
        entries_.push_front(hit);
        return hit;
      }
    return nullptr;
  }
  void insert(std::shared_ptr<const Lattice<D>> lattice) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.remove_if([&](const auto& e) { return e->key == lattice->key; });
    entries_.push_front(std::move(lattice));
    while (entries_.size() > kCapacity) entries_.pop_back();
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.clear();
  }

 private:
  static constexpr std::size_t kCapacity = 4;
  std::mutex mutex_;
  std::list<std::shared_ptr<const Lattice<D>>> entries_;
};

// ---- homotopy words (2D) --------------------------------------------------------------------

/// Reduced words as nodes of a trie: appending a symbol either cancels the last one (the trie
/// parent) or descends to a child, so equal reduced words are equal trie nodes.
class WordTrie {
 public:
  WordTrie() : parent_(1, -1), symbol_(1, 0) {}
  int append(int node, int symbol) {
    if (node != 0 && symbol_[static_cast<std::size_t>(node)] == -symbol)
      return parent_[static_cast<std::size_t>(node)];
    const std::uint64_t key = (static_cast<std::uint64_t>(node) << 32) |
                              static_cast<std::uint32_t>(symbol);
    auto it = children_.find(key);
    if (it != children_.end()) return it->second;
    const int id = static_cast<int>(parent_.size());
    parent_.push_back(node);
    symbol_.push_back(symbol);
    children_.emplace(key, id);
    return id;
  }
  std::vector<int> word(int node) const {
    std::vector<int> w;
    for (; node > 0; node = parent_[static_cast<std::size_t>(node)])
      w.push_back(symbol_[static_cast<std::size_t>(node)]);
    std::reverse(w.begin(), w.end());
    return w;
  }

 private:
  std::vector<int> parent_, symbol_;
  std::unordered_map<std::uint64_t, int> children_;
};

/// Calls emit(symbol) for each ray crossed by the segment p -> q, in crossing order.
template <int D, typename Emit>
void crossings(const Lattice<D>& L, const Vec<D>& p, const Vec<D>& q, Emit&& emit) {
  if constexpr (D == 2) {
    if (L.islands == 0 || p[0] == q[0]) return;
    const bool right = q[0] > p[0];
    const double lo = std::min(p[0], q[0]), hi = std::max(p[0], q[0]);
    // Ray columns c with x_c in [lo, hi).
    const int c0 = std::max(0, static_cast<int>(std::ceil((lo - L.origin[0]) / L.h - 1e-9)));
    int c1 = std::min(L.n[0] - 1, static_cast<int>(std::floor((hi - L.origin[0]) / L.h + 1e-9)));
    if (L.origin[0] + c1 * L.h >= hi - 1e-12 * std::max(1.0, std::abs(hi))) --c1;
    if (c1 < c0) return;
    auto column = [&](int c) {
      const auto& rs = L.rays[static_cast<std::size_t>(c)];
      if (rs.empty()) return;
      const double xc = L.origin[0] + c * L.h;
      const double y = p[1] + (xc - p[0]) / (q[0] - p[0]) * (q[1] - p[1]);
      if (right) {
        for (const auto& [row, id] : rs)
          if (y > L.origin[1] + row * L.h) emit(id + 1);
      } else {
        for (auto it = rs.rbegin(); it != rs.rend(); ++it)
          if (y > L.origin[1] + it->first * L.h) emit(-(it->second + 1));
      }
    };
    if (right)
      for (int c = c0; c <= c1; ++c) column(c);
    else
      for (int c = c1; c >= c0; --c) column(c);
  } else {
    (void)L;
    (void)p;
    (void)q;
    (void)emit;
  }
}

/// The freely reduced word of a polyline.
template <int D>
std::vector<int> reducedWord(const Lattice<D>& L, const PointSet<D>& path) {
  std::vector<int> w;
  for (Eigen::Index i = 0; i + 1 < path.rows(); ++i)
    crossings<D>(L, path.row(i).transpose(), path.row(i + 1).transpose(), [&](int s) {
      if (!w.empty() && w.back() == -s)
        w.pop_back();
      else
        w.push_back(s);
    });
  return w;
}

// ---- search ---------------------------------------------------------------------------------

/// A link between a query point and a lattice node.
struct Anchor {
  Index node;
  double cost;
  std::vector<int> word;  // crossings of the segment, point -> node
};

/// Cost int (1 + w c) ds of the segment a -> b (trapezoid rule on samples h / 2 apart, c
/// interpolated on the lattice); with `requireFree`, +inf when a sample is not free.
template <int D>
double segmentCost(const Lattice<D>& L, const Vec<D>& a, const Vec<D>& b, double w,
                   bool requireFree = false) {
  const double len = (b - a).norm();
  if (len == 0) return 0;
  const int pieces = std::max(1, static_cast<int>(std::ceil(len / (0.5 * L.h))));
  double sum = 0;
  for (int i = 0; i <= pieces; ++i) {
    const Vec<D> x = a + (b - a) * (static_cast<double>(i) / pieces);
    if (requireFree && !L.freeAt(x)) return std::numeric_limits<double>::infinity();
    const double c = L.interpolate(L.cost, x);
    sum += (i == 0 || i == pieces) ? 0.5 * c : c;
  }
  return len * (1.0 + w * sum / pieces);
}

template <int D>
bool segmentFree(const Lattice<D>& L, const Vec<D>& a, const Vec<D>& b) {
  const double len = (b - a).norm();
  const int pieces = std::max(1, static_cast<int>(std::ceil(len / (0.5 * L.h))));
  for (int i = 0; i <= pieces; ++i)
    if (!L.freeAt(a + (b - a) * (static_cast<double>(i) / pieces))) return false;
  return true;
}

/// Valid nodes near x whose straight segment to x is free on the field: the nearest ring of
/// nodes (the cell around x, then growing boxes) that has any.
template <int D>
std::vector<Anchor> anchorsFor(const Lattice<D>& L, const OccupancyField<D>& field,
                               const Vec<D>& x, double w, bool towardsNode, double maxRadius) {
  std::vector<Anchor> out;
  std::array<int, D> base{};
  for (int k = 0; k < D; ++k)
    base[k] = static_cast<int>(std::floor((x[k] - L.origin[k]) / L.h));
  const double res = field.resolution();
  const double spacing = (std::isfinite(res) && res > 0) ? std::min(0.02, 0.5 * res) : 0.02;
  const int rings = std::max(1, static_cast<int>(std::ceil(maxRadius / L.h)));
  for (int ring = 1; ring <= rings && out.empty(); ++ring) {
    std::array<int, D> lo{}, ext{};
    Index count = 1;
    for (int k = 0; k < D; ++k) {
      lo[k] = base[k] - (ring - 1);
      ext[k] = 2 * ring;
      count *= ext[k];
    }
    std::vector<std::pair<double, Index>> cand;
    for (Index j = 0; j < count; ++j) {
      std::array<int, D> c{};
      Index t = j;
      bool shell = false;
      for (int k = 0; k < D; ++k) {
        c[k] = lo[k] + static_cast<int>(t % ext[k]);
        t /= ext[k];
        shell = shell || c[k] == lo[k] || c[k] == lo[k] + ext[k] - 1;
      }
      if (ring > 1 && !shell) continue;  // inner nodes were tried by the previous ring
      if (!L.inside(c)) continue;
      const Index i = L.index(c);
      if (!L.valid(i)) continue;
      cand.push_back({(L.point(c) - x).norm(), i});
    }
    std::sort(cand.begin(), cand.end());
    for (const auto& [dist, i] : cand) {
      if (dist > maxRadius) break;
      const Vec<D> y = L.point(i);
      const int pieces = std::max(1, static_cast<int>(std::ceil(dist / spacing)));
      bool ok = true;
      for (int s = 0; s <= pieces && ok; ++s)
        ok = field.occupancy(Vec<D>(x + (y - x) * (static_cast<double>(s) / pieces))) <
             L.threshold();
      if (!ok) continue;
      Anchor a{i, segmentCost<D>(L, x, y, w), {}};
      const Vec<D>& from = towardsNode ? x : y;
      const Vec<D>& to = towardsNode ? y : x;
      crossings<D>(L, from, to, [&](int s) {
        if (!a.word.empty() && a.word.back() == -s)
          a.word.pop_back();
        else
          a.word.push_back(s);
      });
      out.push_back(std::move(a));
    }
  }
  return out;
}

struct SearchState {
  Index node;    // lattice node, or -1 for the goal
  int trie;      // reduced word so far
  int parent;    // state index, -1 for a start anchor
  int next;      // next state of the same node (another word), -1 at the end
  double g;
  bool closed;
};

/// Per-thread scratch of the search, sized to the lattice once and reused: the first state of
/// each node, valid when its generation matches the current query's.
struct SearchScratch {
  std::vector<std::uint32_t> generation;
  std::vector<std::int32_t> head;
  std::vector<std::uint16_t> words;  // states (distinct words) at the node
  std::uint32_t current = 0;
  void reset(Index size) {
    if (generation.size() != static_cast<std::size_t>(size)) {
      generation.assign(static_cast<std::size_t>(size), 0);
      head.assign(static_cast<std::size_t>(size), -1);
      words.assign(static_cast<std::size_t>(size), 0);
      current = 0;
    }
    if (++current == 0) {  // wrapped: clear once every 2^32 queries
      std::fill(generation.begin(), generation.end(), 0);
      current = 1;
    }
  }
  int first(Index node) const {
    const auto i = static_cast<std::size_t>(node);
    return generation[i] == current ? head[i] : -1;
  }
  int count(Index node) const {
    const auto i = static_cast<std::size_t>(node);
    return generation[i] == current ? words[i] : 0;
  }
  /// Makes `state` the node's first state (a new word there).
  void setFirst(Index node, int state) {
    const auto i = static_cast<std::size_t>(node);
    words[i] = generation[i] == current ? static_cast<std::uint16_t>(words[i] + 1) : 1;
    generation[i] = current;
    head[i] = state;
  }
};

/// One lattice path found by the search: the nodes from the start anchor to the goal anchor.
struct LatticePath {
  std::vector<Index> nodes;
  double cost = 0;
  std::vector<int> word;
};

/// A* over (node, word) from the start anchors to the goal: the best path of each class, in
/// cost order, until `classes` are found, the bound (1 + slack) x the best cost is passed or the
/// expansion cap is hit. `penalised` (3D alternatives) marks nodes whose c counts as 1.
template <int D>
std::vector<LatticePath> search(const Lattice<D>& L, const Vec<D>& goal,
                                const std::vector<Anchor>& starts,
                                const std::vector<Anchor>& goals, double w, int classes,
                                double slack, std::int64_t maxExpansions,
                                const std::vector<char>* penalised,
                                std::int64_t& expansions) {
  // Moves as index offsets (border nodes are invalid, so a valid node's neighbours exist).
  struct Step {
    Index delta;
    double length;
    std::array<int, D> offset;  // offset[0]: column change (2D rays)
    std::vector<Index> corners;
  };
  std::vector<Step> steps;
  for (const auto& m : moves<D>().moves) {
    Step st{0, m.length * L.h, m.offset, {}};
    for (int k = 0; k < D; ++k) st.delta += m.offset[k] * L.stride[k];
    for (const auto& c : m.corners) {
      Index d = 0;
      for (int k = 0; k < D; ++k) d += c[k] * L.stride[k];
      st.corners.push_back(d);
    }
    steps.push_back(std::move(st));
  }
  const bool words = D == 2 && L.islands > 0;
  const int maxWords = words ? std::max(4, 2 * classes) : 1;
  WordTrie trie;
  thread_local SearchScratch scratch;
  scratch.reset(L.size);
  std::vector<SearchState> states;
  states.reserve(1 << 14);
  using Entry = std::pair<double, int>;  // (f, state)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::vector<std::pair<Index, std::size_t>> goalIndex;  // node -> goals[] position
  for (std::size_t j = 0; j < goals.size(); ++j) goalIndex.push_back({goals[j].node, j});
  std::sort(goalIndex.begin(), goalIndex.end());
  int goalHead = -1;  // states of the goal (one per word)

  const float* cost = L.cost.data();
  const std::int32_t* comp = L.component.data();
  const auto c = [&](Index i) {
    if (penalised && (*penalised)[static_cast<std::size_t>(i)]) return 1.0;
    return static_cast<double>(cost[i]);
  };
  // Goal in lattice units relative to the origin: h(v) = |x_v - goal| = L.h |c_v - goalCell|.
  std::array<double, D> goalCell{};
  for (int k = 0; k < D; ++k) goalCell[k] = (goal[k] - L.origin[k]) / L.h;
  const auto heuristicAt = [&](const std::array<int, D>& cv) {
    double d2 = 0;
    for (int k = 0; k < D; ++k) {
      const double x = cv[k] - goalCell[k];
      d2 += x * x;
    }
    return L.h * std::sqrt(d2);
  };
  const auto heuristic = [&](Index i) { return heuristicAt(L.coords(i)); };
  const auto wordOf = [&](int t, const std::vector<int>& symbols) {
    for (int s : symbols) t = trie.append(t, s);
    return t;
  };
  double bound = std::numeric_limits<double>::infinity();
  const auto relax = [&](Index node, int t, double g, int parent, double f) {
    if (f > bound) return;
    int id = node >= 0 ? scratch.first(node) : goalHead;
    while (id >= 0 && states[static_cast<std::size_t>(id)].trie != t)
      id = states[static_cast<std::size_t>(id)].next;
    if (id < 0) {
      // A new word at this node. Near many small islands the words reaching one node multiply
      // (every way round every island); past maxWords per node the later (costlier) ones are
      // dropped, which bounds the search at maxWords states per node: the k best classes need
      // a few prefixes per node, not every one.
      if (node >= 0 && scratch.count(node) >= maxWords) return;
      id = static_cast<int>(states.size());
      const int head = node >= 0 ? scratch.first(node) : goalHead;
      states.push_back({node, t, parent, head, g, false});
      if (node >= 0)
        scratch.setFirst(node, id);
      else
        goalHead = id;
    } else {
      SearchState& s = states[static_cast<std::size_t>(id)];
      if (s.closed || g >= s.g) return;
      s.g = g;
      s.parent = parent;
    }
    open.push({f, id});
  };

  for (const auto& a : starts) relax(a.node, wordOf(0, a.word), a.cost, -1, a.cost + heuristic(a.node));

  // Rays crossed by a move from u in column cu by dx columns (see crossings()).
  const auto cross = [&](Index u, int cu, int dx, Index v, int t) {
    const int col = dx > 0 ? cu : cu - 1;
    const auto& rs = L.rays[static_cast<std::size_t>(col)];
    if (rs.empty()) return t;
    const int row = static_cast<int>((dx > 0 ? u : v) / L.n[0]);  // the end in column `col`
    if (dx > 0) {
      for (const auto& [foot, id] : rs)
        if (row > foot) t = trie.append(t, id + 1);
    } else {
      for (auto it = rs.rbegin(); it != rs.rend(); ++it)
        if (row > it->first) t = trie.append(t, -(it->second + 1));
    }
    return t;
  };

  std::vector<LatticePath> found;
  while (!open.empty()) {
    const auto [f, id] = open.top();
    open.pop();
    if (f > bound) break;
    if (states[static_cast<std::size_t>(id)].closed) continue;
    states[static_cast<std::size_t>(id)].closed = true;
    const SearchState s = states[static_cast<std::size_t>(id)];
    if (++expansions > maxExpansions) break;
    if (s.node < 0) {  // the goal, reached in a new class
      LatticePath p;
      p.cost = s.g;
      p.word = trie.word(s.trie);
      for (int j = s.parent; j >= 0; j = states[static_cast<std::size_t>(j)].parent)
        p.nodes.push_back(states[static_cast<std::size_t>(j)].node);
      std::reverse(p.nodes.begin(), p.nodes.end());
      if (found.empty()) bound = (1.0 + slack) * s.g;
      found.push_back(std::move(p));
      if (static_cast<int>(found.size()) >= classes) break;
      continue;
    }
    const Index u = s.node;
    const double costU = c(u);
    const std::array<int, D> coordU = L.coords(u);
    const int cu = coordU[0];
    for (const Step& st : steps) {
      const Index v = u + st.delta;
      if (comp[v] < 0) continue;
      bool ok = true;
      for (Index d : st.corners)
        if (comp[u + d] < 0) {
          ok = false;
          break;
        }
      if (!ok) continue;
      const double g = s.g + st.length * (1.0 + w * 0.5 * (costU + c(v)));
      const int t = words && st.offset[0] != 0 ? cross(u, cu, st.offset[0], v, s.trie) : s.trie;
      std::array<int, D> cv = coordU;
      for (int k = 0; k < D; ++k) cv[k] += st.offset[k];
      relax(v, t, g, id, g + heuristicAt(cv));
    }
    const auto it = std::lower_bound(goalIndex.begin(), goalIndex.end(),
                                     std::make_pair(u, std::size_t(0)));
    for (auto g = it; g != goalIndex.end() && g->first == u; ++g) {
      const Anchor& a = goals[g->second];
      const double total = s.g + a.cost;
      relax(-1, wordOf(s.trie, a.word), total, id, total);
    }
  }
  return found;
}

/// The corridor of a lattice path: start, nodes, goal, simplified by straight shortcuts that stay
/// free on the lattice, cost no more and (2D) keep the word.
template <int D>
Corridor<D> simplify(const Lattice<D>& L, const LatticePath& lp, const Vec<D>& start,
                     const Vec<D>& goal, double w) {
  const std::size_t m = lp.nodes.size() + 2;
  std::vector<Vec<D>> pts;
  pts.reserve(m);
  pts.push_back(start);
  for (Index i : lp.nodes) pts.push_back(L.point(i));
  pts.push_back(goal);
  // Prefix costs along the lattice path (segments by the same sampler as the shortcuts).
  std::vector<double> prefix(m, 0.0);
  for (std::size_t i = 1; i < m; ++i)
    prefix[i] = prefix[i - 1] + segmentCost<D>(L, pts[i - 1], pts[i], w);
  const auto wordBetween = [&](std::size_t a, std::size_t b) {
    PointSet<D> sub(static_cast<Eigen::Index>(b - a + 1), D);
    for (std::size_t i = a; i <= b; ++i) sub.row(static_cast<Eigen::Index>(i - a)) = pts[i].transpose();
    return reducedWord<D>(L, sub);
  };
  // A shortcut i -> j is taken when the segment is free, costs no more than the path it
  // replaces and (2D) crosses the same rays. Treated as monotone in j: the farthest good j is
  // found by doubling, then bisection (O(log) segment tests per kept vertex).
  const auto good = [&](std::size_t a, std::size_t b) {
    if (b == a + 1) return true;
    if (segmentCost<D>(L, pts[a], pts[b], w, true) > prefix[b] - prefix[a] + 1e-9) return false;
    if (D == 2 && L.islands > 0) {
      PointSet<D> seg(2, D);
      seg.row(0) = pts[a].transpose();
      seg.row(1) = pts[b].transpose();
      if (reducedWord<D>(L, seg) != wordBetween(a, b)) return false;
    }
    return true;
  };
  std::vector<std::size_t> keep = {0};
  std::size_t i = 0;
  while (i + 1 < m) {
    std::size_t lo = i + 1, step = 1;  // lo: good; hi: bad or past the end
    std::size_t hi = m;
    while (lo + step < m) {
      if (!good(i, lo + step)) {
        hi = lo + step;
        break;
      }
      lo += step;
      step *= 2;
    }
    if (hi == m && lo + 1 < m && good(i, m - 1)) lo = m - 1;
    while (hi - lo > 1 && lo + 1 < m) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (mid >= m) break;
      if (good(i, mid))
        lo = mid;
      else
        hi = mid;
    }
    keep.push_back(lo);
    i = lo;
  }
  Corridor<D> c;
  c.path.resize(static_cast<Eigen::Index>(keep.size()), D);
  for (std::size_t k = 0; k < keep.size(); ++k)
    c.path.row(static_cast<Eigen::Index>(k)) = pts[keep[k]].transpose();
  c.length = pathLength<D>(c.path);
  c.cost = 0;
  for (std::size_t k = 1; k < keep.size(); ++k)
    c.cost += segmentCost<D>(L, pts[keep[k - 1]], pts[keep[k]], w);
  c.latticeCost = lp.cost;
  c.word = lp.word;
  return c;
}

/// Points of a polyline at n uniform arc-length fractions.
template <int D>
std::vector<Vec<D>> resample(const PointSet<D>& path, int n) {
  std::vector<double> s(static_cast<std::size_t>(path.rows()), 0.0);
  for (Eigen::Index i = 1; i < path.rows(); ++i)
    s[static_cast<std::size_t>(i)] =
        s[static_cast<std::size_t>(i - 1)] + (path.row(i) - path.row(i - 1)).norm();
  const double total = s.back();
  std::vector<Vec<D>> out;
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double target = total * k / (n - 1);
    while (seg + 2 < s.size() && s[seg + 1] < target) ++seg;
    const double span = s[seg + 1] - s[seg];
    const double a = span > 0 ? std::clamp((target - s[seg]) / span, 0.0, 1.0) : 0.0;
    out.push_back(((1 - a) * path.row(static_cast<Eigen::Index>(seg)) +
                   a * path.row(static_cast<Eigen::Index>(seg + 1)))
                      .transpose());
  }
  return out;
}

/// True when the straight-line homotopy between the two corridors (points at equal arc-length
/// fraction joined by segments) stays free on the lattice.
template <int D>
bool straightLineDeformable(const Lattice<D>& L, const PointSet<D>& a, const PointSet<D>& b) {
  const double len = std::max(pathLength<D>(a), pathLength<D>(b));
  const int n = std::max(3, static_cast<int>(std::ceil(len / (0.5 * L.h))) + 1);
  const auto pa = resample<D>(a, n), pb = resample<D>(b, n);
  for (int k = 0; k < n; ++k)
    if (!segmentFree<D>(L, pa[static_cast<std::size_t>(k)], pb[static_cast<std::size_t>(k)]))
      return false;
  return true;
}

}  // namespace
}  // namespace detail

// ---- GlobalPlanner ------------------------------------------------------------------------

template <int D>
GlobalPlanner<D>::GlobalPlanner(const GlobalPlannerOptions& options, std::vector<Vec<D>> bodyPoints)
    : options_(options), bodyPoints_(std::move(bodyPoints)) {
  options_.validate();
  detail::checkBodyPoints<D>(bodyPoints_, "GlobalPlanner body points");
}

namespace {

/// The field the lattice samples: `field`, or the innermost base of nested FootprintFields,
/// with their bodies summed (Minkowski) into `footprint`.
template <int D>
const OccupancyField<D>& sampledField(const OccupancyField<D>& field,
                                      std::vector<Vec<D>>& footprint) {
  footprint.clear();
  const OccupancyField<D>* f = &field;
  std::vector<Vec<D>> body;
  while (const OccupancyField<D>* base = f->footprintBase(&body)) {
    if (footprint.empty()) {
      footprint = body;
    } else {
      std::vector<Vec<D>> sum;
      for (const auto& a : footprint)
        for (const auto& b : body) sum.push_back(a + b);
      footprint = std::move(sum);
    }
    f = base;
  }
  return *f;
}

template <int D>
detail::LatticeKey<D> keyFor(const OccupancyField<D>& field, const GlobalPlannerOptions& o,
                             const std::vector<Vec<D>>& body) {
  detail::LatticeKey<D> key;
  std::vector<Vec<D>> footprint;
  key.revision = sampledField<D>(field, footprint).revision();
  const Box<D> b = field.bounds();
  if (!b.lo.allFinite() || !b.hi.allFinite() || !((b.hi.array() > b.lo.array()).all()))
    throw InvalidArgument("GlobalPlanner: the field's bounds are empty or not finite");
  double h = o.cellSize;
  if (h == 0) {
    const double res = field.resolution();
    h = (std::isfinite(res) && res > 0) ? 0.5 * res : 0.05;
  }
  // Coarsen until the lattice fits maxNodes.
  const double maxNodes = static_cast<double>(o.resolvedMaxNodes(D));
  for (;;) {
    double nodes = 1;
    for (int k = 0; k < D; ++k) nodes *= std::floor(b.size()[k] / h + 1e-9) + 1;
    if (nodes <= maxNodes) break;
    h *= std::pow(nodes / maxNodes, 1.0 / D) * 1.0001;
  }
  key.cellSize = h;
  key.threshold = o.validThreshold;
  key.fillRadius = o.footprintRadius;
  key.minObstacleSize = o.minObstacleSize;
  key.maxNodes = o.resolvedMaxNodes(D);
  const auto offset = [h](const Vec<D>& u) {
    std::array<int, D> off{};
    for (int k = 0; k < D; ++k) off[k] = static_cast<int>(std::lround(u[k] / h));
    return off;
  };
  for (const auto& u : body) key.bodyOffsets.push_back(offset(u));
  for (const auto& u : footprint) key.footprintOffsets.push_back(offset(u));
  std::sort(key.footprintOffsets.begin(), key.footprintOffsets.end());
  key.footprintOffsets.erase(std::unique(key.footprintOffsets.begin(), key.footprintOffsets.end()),
                             key.footprintOffsets.end());
  return key;
}

}  // namespace

template <int D>
std::shared_ptr<const detail::Lattice<D>> GlobalPlanner<D>::latticeFor(
    const OccupancyField<D>& field, double* waitedSeconds) const {
  const detail::LatticeKey<D> key = keyFor<D>(field, options_, bodyPoints_);
  std::lock_guard<std::mutex> lock(mutex_);
  if (lattice_ && lattice_->key == key) return lattice_;
  auto& cache = detail::LatticeCache<D>::instance();
  if (auto hit = cache.find(key)) {
    lattice_ = hit;
    return lattice_;
  }
  const auto t0 = detail::Clock::now();
  std::vector<Vec<D>> footprint;
  std::shared_ptr<const detail::Lattice<D>> built =
      detail::buildLattice<D>(sampledField<D>(field, footprint), key);
  if (waitedSeconds) *waitedSeconds = detail::since(t0);
  cache.insert(built);
  lattice_ = built;
  return lattice_;
}

template <int D>
LatticeInfo GlobalPlanner<D>::build(const OccupancyField<D>& field) const {
  return latticeFor(field, nullptr)->info();
}

template <int D>
LatticeInfo GlobalPlanner<D>::refresh(const OccupancyField<D>& field, const Box<D>& changed) const {
  const detail::LatticeKey<D> key = keyFor<D>(field, options_, bodyPoints_);
  std::shared_ptr<const detail::Lattice<D>> old;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    old = lattice_;
  }
  if (!old || !old->key.sameShape(key) || old->origin != field.bounds().lo)
    return build(field);
  if (old->key == key) return old->info();
  const auto t0 = detail::Clock::now();
  auto L = std::make_shared<detail::Lattice<D>>(*old);
  L->key = key;
  // Nodes whose p may have changed, then those whose footprint reads them.
  int reach = 0, wrapped = 0;
  for (const auto& o : key.bodyOffsets)
    for (int k = 0; k < D; ++k) reach = std::max(reach, std::abs(o[k]));
  for (const auto& o : key.footprintOffsets)
    for (int k = 0; k < D; ++k) wrapped = std::max(wrapped, std::abs(o[k]));
  const int fill = static_cast<int>(std::ceil(key.fillRadius / L->h)) + 1;
  std::array<int, D> plo{}, phi{}, wlo{}, whi{}, flo{}, fhi{};
  for (int k = 0; k < D; ++k) {
    plo[k] = std::clamp(static_cast<int>(std::floor((changed.lo[k] - L->origin[k]) / L->h)) - 1, 0, L->n[k]);
    phi[k] = std::clamp(static_cast<int>(std::ceil((changed.hi[k] - L->origin[k]) / L->h)) + 2, 0, L->n[k]);
    wlo[k] = std::max(0, plo[k] - wrapped);
    whi[k] = std::min(L->n[k], phi[k] + wrapped);
    flo[k] = std::max(0, wlo[k] - reach - fill);
    fhi[k] = std::min(L->n[k], whi[k] + reach + fill);
  }
  std::vector<Vec<D>> footprint;
  detail::queryOccupancy<D>(*L, sampledField<D>(field, footprint), plo, phi);
  detail::footprintMax<D>(*L, wlo, whi);
  detail::footprintValues<D>(*L, flo, fhi);
  if (key.fillRadius > 0) detail::applyDiscFootprint<D>(*L, flo, fhi, key.fillRadius / L->h);
  detail::labelComponents<D>(*L, key.minObstacleSize);
  L->buildSeconds = detail::since(t0);
  std::shared_ptr<const detail::Lattice<D>> done = L;
  detail::LatticeCache<D>::instance().insert(done);
  std::lock_guard<std::mutex> lock(mutex_);
  lattice_ = done;
  return done->info();
}

template <int D>
LatticeInfo GlobalPlanner<D>::info() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lattice_ ? lattice_->info() : LatticeInfo{};
}

template <int D>
void GlobalPlanner<D>::clearCache() {
  detail::LatticeCache<D>::instance().clear();
}

template <int D>
std::vector<int> GlobalPlanner<D>::homotopyWord(const PointSet<D>& polyline) const {
  std::shared_ptr<const detail::Lattice<D>> L;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    L = lattice_;
  }
  if (!L) return {};
  return detail::reducedWord<D>(*L, polyline);
}

template <int D>
GlobalPlan<D> GlobalPlanner<D>::plan(const OccupancyField<D>& field, const Vec<D>& start,
                                     const Vec<D>& goal, double occupancyWeight) const {
  detail::checkEndpoint<D>(field, start, "start");
  detail::checkEndpoint<D>(field, goal, "goal");
  GlobalPlan<D> out;
  const auto t0 = detail::Clock::now();
  const double thr = options_.validThreshold;
  if (field.occupancy(start) >= thr) {
    out.status = PlannerStatus::InvalidStart;
    out.message = "the start is occupied";
    out.seconds = detail::since(t0);
    return out;
  }
  if (field.occupancy(goal) >= thr) {
    out.status = PlannerStatus::InvalidGoal;
    out.message = "the goal is occupied";
    out.seconds = detail::since(t0);
    return out;
  }
  double waited = 0;
  const auto L = latticeFor(field, &waited);
  out.buildSeconds = waited;
  const auto q0 = detail::Clock::now();
  const double w = occupancyWeight >= 0 ? occupancyWeight
                   : options_.occupancyWeight >= 0 ? options_.occupancyWeight
                                                   : 4.0;
  const double reach = options_.footprintRadius + 3.0 * L->h;
  const auto starts = detail::anchorsFor<D>(*L, field, start, w, true, reach);
  const auto goals = detail::anchorsFor<D>(*L, field, goal, w, false, reach);
  const auto finish = [&](const std::string& why) {
    out.status = PlannerStatus::NoSolution;
    out.message = why;
    out.seconds = detail::since(q0);
    return out;
  };
  std::ostringstream where;
  where.precision(3);
  if (starts.empty()) {
    where << "no free lattice node within " << reach << " m of the start (lattice spacing "
          << L->h << " m): the robot's footprint does not fit there";
    return finish(where.str());
  }
  if (goals.empty()) {
    where << "no free lattice node within " << reach << " m of the goal (lattice spacing "
          << L->h << " m): the robot's footprint does not fit there";
    return finish(where.str());
  }
  bool connected = false;
  for (const auto& a : starts)
    for (const auto& b : goals)
      connected = connected || L->component[static_cast<std::size_t>(a.node)] ==
                                   L->component[static_cast<std::size_t>(b.node)];
  if (!connected) {
    where << "no collision-free path at the lattice's resolution (" << L->h
          << " m): start and goal lie in different free regions";
    return finish(where.str());
  }
  const std::int64_t cap =
      options_.maxExpansions > 0 ? options_.maxExpansions : 8 * L->size;
  std::vector<detail::LatticePath> paths;
  if (D == 2 || options_.corridors == 1) {
    paths = detail::search<D>(*L, goal, starts, goals, w, options_.corridors,
                              options_.corridorSlack, cap, nullptr, out.expansions);
  } else {
    // 3D alternatives: repeated searches with the occupancy taken as 1 near earlier corridors
    // (a tube of `radius` round each), except within `radius` of start and goal, where every
    // corridor must pass: penalising the ends too makes the f-bound of the next search several
    // times the first corridor's cost, so A* expands most of the lattice. The alternatives
    // together get at most 2 x the first search's expansions (they are optional: fewer
    // corridors come back when they need more).
    const double radius = options_.alternativeRadius > 0 ? options_.alternativeRadius : 1.0;
    const int rad = static_cast<int>(std::ceil(radius / L->h));
    std::vector<char> penalised(static_cast<std::size_t>(L->size), 0);
    std::vector<detail::Index> seedOf(static_cast<std::size_t>(L->size), -1);
    const auto cellOf = [&](const Vec<D>& x) {
      std::array<int, D> c{};
      for (int k = 0; k < D; ++k) c[k] = static_cast<int>(std::lround((x[k] - L->origin[k]) / L->h));
      return c;
    };
    const std::array<int, D> startCell = cellOf(start), goalCell = cellOf(goal);
    const auto within = [&](const std::array<int, D>& a, const std::array<int, D>& b) {
      double d2 = 0;
      for (int k = 0; k < D; ++k) d2 += double(a[k] - b[k]) * (a[k] - b[k]);
      return d2 <= double(rad) * rad;
    };
    std::int64_t budget = 0;
    for (int attempt = 0; attempt < 2 * options_.corridors &&
                          static_cast<int>(paths.size()) < options_.corridors;
         ++attempt) {
      std::int64_t used = 0;
      auto found = detail::search<D>(*L, goal, starts, goals, w, 1, 0.0,
                                     attempt == 0 ? cap : std::min(cap, budget),
                                     attempt == 0 ? nullptr : &penalised, used);
      out.expansions += used;
      if (attempt == 0)
        budget = std::max<std::int64_t>(2 * used, 1 << 16);
      else
        budget -= used;
      if (found.empty()) break;
      detail::LatticePath p = std::move(found.front());
      // Its cost without the penalty, for the slack test.
      double cost = 0;
      {
        PointSet<D> poly(static_cast<Eigen::Index>(p.nodes.size()) + 2, D);
        poly.row(0) = start.transpose();
        for (std::size_t i = 0; i < p.nodes.size(); ++i)
          poly.row(static_cast<Eigen::Index>(i) + 1) = L->point(p.nodes[i]).transpose();
        poly.row(poly.rows() - 1) = goal.transpose();
        for (Eigen::Index i = 1; i < poly.rows(); ++i)
          cost += detail::segmentCost<D>(*L, poly.row(i - 1).transpose(), poly.row(i).transpose(), w);
      }
      p.cost = cost;
      // The tube: a flood from the corridor's nodes, each cell taking its seed's distance, so
      // only cells within `rad` of the corridor are visited.
      std::vector<detail::Index> queue(p.nodes.begin(), p.nodes.end());
      for (detail::Index node : p.nodes) seedOf[static_cast<std::size_t>(node)] = node;
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const detail::Index u = queue[qi];
        const auto cu = L->coords(u);
        const auto seed = L->coords(seedOf[static_cast<std::size_t>(u)]);
        if (!within(cu, startCell) && !within(cu, goalCell))
          penalised[static_cast<std::size_t>(u)] = 1;
        for (int k = 0; k < D; ++k)
          for (int dir = -1; dir <= 1; dir += 2) {
            std::array<int, D> cv = cu;
            cv[k] += dir;
            if (!L->inside(cv) || !within(cv, seed)) continue;
            const detail::Index v = L->index(cv);
            if (seedOf[static_cast<std::size_t>(v)] >= 0) continue;
            seedOf[static_cast<std::size_t>(v)] = seedOf[static_cast<std::size_t>(u)];
            queue.push_back(v);
          }
      }
      for (detail::Index v : queue) seedOf[static_cast<std::size_t>(v)] = -1;
      paths.push_back(std::move(p));
      if (budget <= 0) break;
    }
  }
  for (const auto& p : paths) {
    Corridor<D> c = detail::simplify<D>(*L, p, start, goal, w);
    if constexpr (D == 3) {
      bool distinct = true;
      for (const auto& e : out.corridors)
        distinct = distinct && !detail::straightLineDeformable<D>(*L, e.path, c.path);
      if (!distinct) continue;
    }
    out.corridors.push_back(std::move(c));
  }
  std::stable_sort(out.corridors.begin(), out.corridors.end(),
                   [](const Corridor<D>& a, const Corridor<D>& b) { return a.cost < b.cost; });
  if (!out.corridors.empty()) {
    const double bound = (1.0 + options_.corridorSlack) * out.corridors.front().cost;
    out.corridors.erase(std::remove_if(out.corridors.begin() + 1, out.corridors.end(),
                                       [&](const Corridor<D>& c) { return c.cost > bound; }),
                        out.corridors.end());
  }
  if (out.corridors.empty())
    return finish("the search ended (" + std::to_string(out.expansions) +
                  " states expanded, the cap) before reaching the goal");
  out.status = PlannerStatus::ExactSolution;
  out.seconds = detail::since(q0);
  return out;
}

template class GlobalPlanner<2>;
template class GlobalPlanner<3>;

}  // namespace sfgmp
