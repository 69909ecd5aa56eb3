#pragma once
// World: entities and their components (sparse-set pools, one per type, made
// on first use). Components are plain structs; systems are free functions
// over views (see view.hpp).
//
// Entities. create() hands out {index, generation}. destroy() removes every
// component and bumps the slot's generation, so the old id is no longer
// alive() and never equals a later entity. A slot whose generation would wrap
// is retired, never reused: a destroyed id never aliases a later one.
//
// Contracts (OSSA_ASSERT, on in every build type): get/add/remove/destroy on
// a dead entity, get<T> of a missing T, add<T> of a present T.
//
// Changing the world while views iterate (a view lives for its range-for
// loop or its each() call; views may nest):
//  - create() and add/remove of types no live view iterates: always allowed.
//  - remove<T>(e) / destroy(e) where a live view iterates T: allowed only for
//    the entity each such view is visiting now ("the current entity"). The
//    loop then goes on with the next entity; references to the removed
//    components dangle, others stay valid. Removing another entity's T is a
//    contract violation (it would move the current entity's component or make
//    the view visit an entity twice).
//  - add<T> where a live view iterates T: contract violation (it could
//    reallocate the pool under the loop's references). Collect the entities
//    and add after the loop.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "ossa/core/assert.hpp"
#include "ossa/ecs/entity.hpp"
#include "ossa/ecs/pool.hpp"
#include "ossa/ecs/view.hpp"

namespace ossa {

class World {
 public:
  World() = default;
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) noexcept = default;  ///< not while a view is alive
  World& operator=(World&&) noexcept = default;

  /// A new entity with no components.
  Entity create();
  /// Removes all of e's components and frees its id. Precondition: alive(e).
  void destroy(Entity e);
  /// True while e was created and not destroyed.
  bool alive(Entity e) const {
    return e.index < generations_.size() && generations_[e.index] == e.generation && used_[e.index];
  }
  /// Number of alive entities.
  std::size_t size() const { return alive_count_; }

  /// Adds a T built from args (constructor, else aggregate init) and returns it.
  /// Preconditions: alive(e), !has<T>(e), no live view iterates T.
  template <class T, class... Args>
  T& add(Entity e, Args&&... args) {
    OSSA_ASSERT(alive(e), "World::add on a dead entity");
    detail::Pool<T>& p = pool<T>();
    OSSA_ASSERT(!p.contains(e), "World::add: the entity already has this component");
    OSSA_ASSERT(p.locks == 0, "World::add of a component type that a live view is iterating");
    return p.emplace(e, std::forward<Args>(args)...);
  }
  /// Same as add (EnTT's name).
  template <class T, class... Args>
  T& emplace(Entity e, Args&&... args) { return add<T>(e, std::forward<Args>(args)...); }

  /// e's T. Preconditions: alive(e), has<T>(e).
  template <class T>
  T& get(Entity e) {
    T* t = try_get<T>(e);
    OSSA_ASSERT(t != nullptr, "World::get: the entity is dead or lacks this component");
    return *t;
  }
  template <class T>
  const T& get(Entity e) const { return const_cast<World*>(this)->get<T>(e); }

  /// e's T, or nullptr when e is dead or has none.
  template <class T>
  T* try_get(Entity e) {
    detail::Pool<T>* p = find<T>();
    return p && p->contains(e) ? &p->get(e) : nullptr;
  }
  template <class T>
  const T* try_get(Entity e) const { return const_cast<World*>(this)->try_get<T>(e); }

  /// True when e is alive and has a T.
  template <class T>
  bool has(Entity e) const {
    const detail::Pool<T>* p = const_cast<World*>(this)->find<T>();
    return p && p->contains(e);
  }

  /// Removes e's T; returns whether it had one. Precondition: alive(e); see the rules above.
  template <class T>
  bool remove(Entity e) {
    OSSA_ASSERT(alive(e), "World::remove on a dead entity");
    detail::Pool<T>* p = find<T>();
    if (!p || !p->contains(e)) return false;
    checkRemoval(*p, e);
    p->erase(e);
    return true;
  }

  /// Number of entities with a T.
  template <class T>
  std::size_t count() const {
    const detail::Pool<T>* p = const_cast<World*>(this)->find<T>();
    return p ? p->size() : 0;
  }

  /// The entities having every C; `const C` gives read-only access.
  template <class... C>
  View<C...> view() {
    return View<C...>(std::tuple<detail::Pool<std::remove_const_t<C>>*...>(&pool<std::remove_const_t<C>>()...),
                      iterations_);
  }

 private:
  template <class T>
  detail::Pool<T>* find() {
    static_assert(!std::is_const_v<T> && !std::is_reference_v<T>, "name the plain component type");
    const std::size_t id = detail::typeId<T>();
    return id < pools_.size() ? static_cast<detail::Pool<T>*>(pools_[id].get()) : nullptr;
  }
  template <class T>
  detail::Pool<T>& pool() {
    const std::size_t id = detail::typeId<T>();
    if (id >= pools_.size()) pools_.resize(id + 1);
    if (!pools_[id]) pools_[id] = std::make_unique<detail::Pool<T>>();
    return static_cast<detail::Pool<T>&>(*pools_[id]);
  }
  void checkRemoval(const detail::PoolBase& p, Entity e) const;

  std::vector<std::unique_ptr<detail::PoolBase>> pools_;  ///< by detail::typeId<T>(); null = never used
  std::vector<std::uint32_t> generations_;  ///< per slot: generation of the entity living (or next to live) there
  std::vector<bool> used_;                  ///< per slot: an entity lives there
  std::vector<std::uint32_t> free_;         ///< slots to reuse, LIFO
  std::size_t alive_count_ = 0;
  std::vector<detail::Iteration*> iterations_;  ///< live views, innermost last
};

}  // namespace ossa
