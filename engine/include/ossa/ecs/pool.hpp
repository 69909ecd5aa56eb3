#pragma once
// Sparse-set component storage (internal to World; users never name a pool).
//
// A pool of T keeps three arrays: `dense` (the entities that have a T, packed),
// `data` (their T values, same order) and `sparse` (entity index -> position in
// dense, or kAbsent). Add appends; remove moves the last element into the hole
// (swap-and-pop), so both are O(1) and the arrays never have holes. Capacity is
// never given back, so a steady-state frame does not allocate.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "ossa/core/assert.hpp"
#include "ossa/ecs/entity.hpp"

namespace ossa::detail {

inline constexpr std::uint32_t kAbsent = 0xFFFFFFFFu;

/// The type-erased part of a pool: membership, and erase without knowing T.
class PoolBase {
 public:
  virtual ~PoolBase() = default;
  /// Removes e's component. Precondition: contains(e).
  virtual void erase(Entity e) = 0;

  bool contains(Entity e) const {
    return e.index < sparse_.size() && sparse_[e.index] != kAbsent && dense_[sparse_[e.index]] == e;
  }
  std::size_t size() const { return dense_.size(); }
  /// Position of e in the dense arrays. Precondition: contains(e).
  std::uint32_t position(Entity e) const { return sparse_[e.index]; }
  const std::vector<Entity>& entities() const { return dense_; }

  int locks = 0;  ///< number of live views iterating this pool (0 = free to add to)

 protected:
  std::vector<std::uint32_t> sparse_;  ///< entity index -> dense position, kAbsent when none
  std::vector<Entity> dense_;          ///< packed entities owning a component
};

/// Components of one type T.
template <class T>
class Pool final : public PoolBase {
  static_assert(!std::is_same_v<T, bool>, "std::vector<bool> has no T&; wrap the bool in a struct");
  static_assert(std::is_move_constructible_v<T> && std::is_move_assignable_v<T>,
                "components must be movable (swap-and-pop)");

 public:
  template <class... Args>
  T& emplace(Entity e, Args&&... args) {
    if (e.index >= sparse_.size()) sparse_.resize(std::size_t{e.index} + 1, kAbsent);
    if constexpr (std::is_constructible_v<T, Args...>)
      data_.emplace_back(std::forward<Args>(args)...);
    else
      data_.push_back(T{std::forward<Args>(args)...});  // aggregates: add<Transform>(e, vec3{...})
    sparse_[e.index] = static_cast<std::uint32_t>(dense_.size());
    dense_.push_back(e);
    return data_.back();
  }

  void erase(Entity e) override {
    const std::uint32_t hole = sparse_[e.index];
    const std::uint32_t last = static_cast<std::uint32_t>(dense_.size() - 1);
    if (hole != last) {
      data_[hole] = std::move(data_[last]);
      dense_[hole] = dense_[last];
      sparse_[dense_[hole].index] = hole;
    }
    data_.pop_back();
    dense_.pop_back();
    sparse_[e.index] = kAbsent;
  }

  T& get(Entity e) { return data_[sparse_[e.index]]; }
  T& at(std::uint32_t position) { return data_[position]; }

 private:
  std::vector<T> data_;
};

/// One running iteration (a live View or an each() call): the pools it reads
/// and the entity it is visiting now. World keeps a stack of them to check the
/// add/remove-during-iteration rules (see world.hpp).
struct Iteration {
  const PoolBase* const* pools = nullptr;  ///< the pools of the view
  std::size_t pool_count = 0;
  Entity current{};                        ///< entity being visited; null before begin / after end

  bool touches(const PoolBase* p) const {
    for (std::size_t i = 0; i < pool_count; ++i)
      if (pools[i] == p) return true;
    return false;
  }
};

/// Process-wide dense id per component type, assigned on first use.
inline std::atomic<std::size_t> next_type_id{0};
template <class T>
std::size_t typeId() {
  static const std::size_t id = next_type_id.fetch_add(1);
  return id;
}

}  // namespace ossa::detail
