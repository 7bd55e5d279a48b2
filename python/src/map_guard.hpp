#pragma once
/// \file map_guard.hpp
/// \brief The lock of a Python map object. The bindings release the GIL, so Python threads call
/// into one map at once; the C++ contract (const calls concurrently, mutation exclusive) is kept
/// for them by a reader-writer lock per map, taken once per call, not per point:
///  - a call that reads the map (queries, planners, rendering, metrics, saving, copying) holds
///    ReadLock for its whole duration: all its points see one version of the map;
///  - a call that changes it (train, partial_fit, setting weights or steps) holds WriteLock, and
///    waits for the readers in flight (and they for it);
///  - a thread that holds a ReadLock may read again (a planner's callback querying the map it
///    plans on); changing the map from inside such a call raises RuntimeError (it would wait
///    for itself).
/// Locks are taken with the GIL released (py::gil_scoped_release first), so a reader whose
/// Python callback needs the GIL can never wait for a thread that holds it.

#include "sfgmp/hilbert_map.hpp"

#include <algorithm>
#include <atomic>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace sfgmp::python {

/// \brief Raised (as sfgmp.NotFittedError, a ValueError and AttributeError like scikit-learn's)
/// when a map built as an estimator, HilbertMap2D(**options), is used before fit/partial_fit.
struct NotFitted : std::exception {
  explicit NotFitted(std::string m) : message(std::move(m)) {}
  const char* what() const noexcept override { return message.c_str(); }
  std::string message;
};

/// \brief The lock of one map (a copy of a map gets a lock of its own).
class MapGuard {
 public:
  MapGuard() = default;
  MapGuard(const MapGuard&) {}
  MapGuard& operator=(const MapGuard&) { return *this; }
  virtual ~MapGuard() = default;

 protected:
  /// \brief Called by ReadLock with the lock held: throws when there is nothing to read yet.
  virtual void checkReadable() const {}

  /// \brief Runs f() with the map read-locked: at no cost when a ReadLock is held on it (by this
  /// call's thread, or by the call whose parallel workers run f), else under a shared lock of
  /// its own: correct even for a reader that took no ReadLock, only slower.
  template <class F>
  auto whileReadLocked(F&& f) const {
    if (readers_.load(std::memory_order_acquire) > 0) return f();
    std::shared_lock<std::shared_mutex> lock(mutex_);
    return f();
  }

 private:
  friend class ReadLock;
  friend class WriteLock;
  mutable std::shared_mutex mutex_;
  mutable std::atomic<int> readers_{0};  // ReadLocks held on this map, by any thread
};

namespace detail {
/// \brief The maps this thread holds a lock on.
inline std::vector<const MapGuard*>& locksHere() {
  thread_local std::vector<const MapGuard*> held;
  return held;
}
}  // namespace detail

/// \brief Holds `object`'s map shared for a call (nothing when it is not a guarded map, or when
/// this thread already holds it). Construct with the GIL released.
class ReadLock {
 public:
  template <class T>
  explicit ReadLock(const T& object) : guard_(dynamic_cast<const MapGuard*>(&object)) {
    auto& held = detail::locksHere();
    if (guard_ == nullptr || std::find(held.begin(), held.end(), guard_) != held.end()) {
      guard_ = nullptr;
      return;
    }
    guard_->mutex_.lock_shared();
    try {
      guard_->checkReadable();
    } catch (...) {
      guard_->mutex_.unlock_shared();
      throw;
    }
    guard_->readers_.fetch_add(1, std::memory_order_acq_rel);
    held.push_back(guard_);
  }
  ~ReadLock() {
    if (guard_ == nullptr) return;
    auto& held = detail::locksHere();
    held.erase(std::find(held.begin(), held.end(), guard_));
    guard_->readers_.fetch_sub(1, std::memory_order_acq_rel);
    guard_->mutex_.unlock_shared();
  }
  ReadLock(const ReadLock&) = delete;
  ReadLock& operator=(const ReadLock&) = delete;

 private:
  const MapGuard* guard_;
};

/// \brief Holds a map exclusively for a call that changes it. Construct with the GIL released;
/// throws std::runtime_error (RuntimeError) when this thread is inside a call reading the map.
class WriteLock {
 public:
  explicit WriteLock(const MapGuard& guard) : guard_(guard) {
    auto& held = detail::locksHere();
    if (std::find(held.begin(), held.end(), &guard_) != held.end())
      throw std::runtime_error(
          "this map cannot be changed (train, partial_fit, weights, steps) from inside a call "
          "that is reading it, e.g. from a planner's callback");
    guard_.mutex_.lock();
    held.push_back(&guard_);
  }
  ~WriteLock() {
    auto& held = detail::locksHere();
    held.erase(std::find(held.begin(), held.end(), &guard_));
    guard_.mutex_.unlock();
  }
  WriteLock(const WriteLock&) = delete;
  WriteLock& operator=(const WriteLock&) = delete;

 private:
  const MapGuard& guard_;
};

/// \brief The HilbertMap a Python HilbertMap2D / 3D object holds: the map and its lock. Its
/// point queries (what planners call) run under the lock of the call that made them.
///
/// A map made as a scikit-learn estimator, HilbertMap2D(**options), starts unfitted: it holds
/// its options and a one-feature placeholder that nothing reads (every reading call takes a
/// ReadLock, which raises NotFitted; bounds() and resolution() raise it too) until fit() or
/// the first partial_fit() replaces it with a real map (under the WriteLock).
template <int D>
class GuardedHilbertMap final : public HilbertMap<D>, public MapGuard {
 public:
  using Point = Vec<D>;
  explicit GuardedHilbertMap(HilbertMap<D>&& map) : HilbertMap<D>(std::move(map)) {}
  GuardedHilbertMap(std::unique_ptr<FeatureMap<D>> features, const HilbertMapOptions& options,
                    const Box<D>& bounds)
      : HilbertMap<D>(std::move(features), options, bounds) {}
  GuardedHilbertMap(const GuardedHilbertMap& other)
      : HilbertMap<D>(other), MapGuard(other), fitted_(other.fitted()) {}

  /// \brief An estimator not fitted yet, with `options` for its first fit.
  static GuardedHilbertMap unfitted(const HilbertMapOptions& options) {
    GuardedHilbertMap map(std::make_unique<RandomFourierFeatures<D>>(1, 1.0, 0), options, Box<D>{});
    map.fitted_ = false;
    return map;
  }

  /// \brief False until fit() or partial_fit() gave the map features and bounds.
  bool fitted() const { return fitted_.load(std::memory_order_acquire); }

  /// \brief Becomes `map` (fit in place). Call with the WriteLock held.
  void replace(HilbertMap<D>&& map) {
    HilbertMap<D>::operator=(std::move(map));
    fitted_.store(true, std::memory_order_release);
  }

  /// \brief Raises NotFitted naming the class unless the map is fitted.
  void requireFitted() const {
    if (!fitted())
      throw NotFitted("this HilbertMap" + std::to_string(D) +
                      "D is not fitted yet: call fit(X, y) or partial_fit(X, y) first");
  }

  Box<D> bounds() const override {
    requireFitted();
    return HilbertMap<D>::bounds();
  }
  double resolution() const override {
    requireFitted();
    return HilbertMap<D>::resolution();
  }
  double occupancy(const Point& x) const override {
    return whileReadLocked([&] { return HilbertMap<D>::occupancy(x); });
  }
  double occupancy(const Point& x, Point& gradient) const override {
    return whileReadLocked([&] { return HilbertMap<D>::occupancy(x, gradient); });
  }
  void occupancyBatch(const Eigen::Ref<const PointSet<D>>& x,
                      Eigen::Ref<Eigen::VectorXd> p) const override {
    const ReadLock lock(*this);
    HilbertMap<D>::occupancyBatch(x, p);
  }
  void occupancyBatch(const Eigen::Ref<const PointSet<D>>& x, Eigen::Ref<Eigen::VectorXd> p,
                      Eigen::Ref<PointSet<D>> gradient) const override {
    const ReadLock lock(*this);
    HilbertMap<D>::occupancyBatch(x, p, gradient);
  }

 protected:
  void checkReadable() const override { requireFitted(); }

 private:
  std::atomic<bool> fitted_{true};
};

}  // namespace sfgmp::python
