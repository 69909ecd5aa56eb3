#pragma once
// Entity: a generational id. The index names a slot; the generation is bumped
// each time the slot is freed, so a destroyed entity's id never compares equal
// to (or finds the components of) a later entity in the same slot.
#include <cstdint>
#include <functional>

namespace ossa {

struct Entity {
  std::uint32_t index = 0xFFFFFFFFu;  ///< slot; 0xFFFFFFFF = null
  std::uint32_t generation = 0;       ///< version of the slot

  bool null() const { return index == 0xFFFFFFFFu; }
  explicit operator bool() const { return !null(); }
  friend bool operator==(Entity, Entity) = default;
};

inline constexpr Entity kNullEntity{};

}  // namespace ossa

template <>
struct std::hash<ossa::Entity> {
  std::size_t operator()(ossa::Entity e) const noexcept {
    return std::hash<std::uint64_t>{}((std::uint64_t{e.generation} << 32) | e.index);
  }
};
