#include "ossa/ecs/world.hpp"

namespace ossa {

Entity World::create() {
  Entity e;
  if (!free_.empty()) {
    e.index = free_.back();
    free_.pop_back();
  } else {
    OSSA_ASSERT(generations_.size() < 0xFFFFFFFFu, "World::create: out of entity slots");
    e.index = static_cast<std::uint32_t>(generations_.size());
    generations_.push_back(0);
    used_.push_back(false);
  }
  e.generation = generations_[e.index];
  used_[e.index] = true;
  ++alive_count_;
  return e;
}

void World::destroy(Entity e) {
  OSSA_ASSERT(alive(e), "World::destroy on a dead entity");
  for (const auto& p : pools_)
    if (p && p->contains(e)) checkRemoval(*p, e);
  for (const auto& p : pools_)
    if (p && p->contains(e)) p->erase(e);
  used_[e.index] = false;
  --alive_count_;
  // Retire a slot whose generation would wrap: its next id would equal an old one.
  if (generations_[e.index] == 0xFFFFFFFFu) return;
  ++generations_[e.index];
  free_.push_back(e.index);
}

void World::checkRemoval(const detail::PoolBase& p, Entity e) const {
  if (p.locks == 0) return;
  for (const detail::Iteration* it : iterations_)
    if (it->touches(&p))
      OSSA_ASSERT(it->current == e,
                  "World::remove/destroy during iteration of that component type: only the current entity may lose it");
}

}  // namespace ossa
