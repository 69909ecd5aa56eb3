#pragma once
// View<C...>: the entities that have every component C, with access to them.
// Obtained from World::view<A, const B>(); a `const` type gives `const B&`.
//
//   for (auto [e, player, skel] : world.view<AnimationPlayer, const Skeleton>()) ...
//   world.view<Transform>().each([](Entity e, Transform& t) { ... });
//
// Iteration walks the smallest of the pools (the "lead") by position from the
// back to the front and skips entities that lack another C. The rules for
// changing the world while a view is alive are in world.hpp. A view is a
// scoped object (not copyable or movable): it locks its pools while it lives.
#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <vector>

#include "ossa/ecs/pool.hpp"

namespace ossa {

template <class... C>
class View {
  static_assert(sizeof...(C) > 0, "a view needs at least one component type");
  static constexpr std::size_t N = sizeof...(C);
  using Pools = std::tuple<detail::Pool<std::remove_const_t<C>>*...>;

 public:
  /// (entity, C&...) with const C giving const C&.
  using value_type = std::tuple<Entity, C&...>;

  class iterator {
   public:
    using value_type = View::value_type;
    using difference_type = std::ptrdiff_t;
    iterator() = default;
    value_type operator*() const {
      const Entity e = view_->lead_->entities()[pos_ - 1];
      return view_->fetch(e);
    }
    iterator& operator++() { --pos_; settle(); return *this; }
    void operator++(int) { ++*this; }
    friend bool operator==(const iterator& a, const iterator& b) { return a.pos_ == b.pos_; }

   private:
    friend class View;
    iterator(View* v, std::size_t pos) : view_(v), pos_(pos) {}
    // Moves back to the next entity that has every component; records it as current.
    void settle() {
      const auto& dense = view_->lead_->entities();
      if (pos_ > dense.size()) pos_ = dense.size();  // the current entity may have been removed
      while (pos_ > 0 && !view_->all(dense[pos_ - 1])) --pos_;
      view_->iteration_.current = pos_ > 0 ? dense[pos_ - 1] : Entity{};
    }
    View* view_ = nullptr;
    std::size_t pos_ = 0;  ///< 1 + position of the current entity in the lead pool; 0 = end
  };

  View(Pools pools, std::vector<detail::Iteration*>& stack) : pools_(pools), stack_(stack) {
    std::size_t i = 0;
    std::apply([&](auto*... p) { ((all_[i++] = p), ...); }, pools_);
    lead_ = all_[0];
    for (const detail::PoolBase* p : all_)
      if (p->size() < lead_->size()) lead_ = p;
    for (detail::PoolBase* p : all_) ++p->locks;
    iteration_.pools = all_.data();
    iteration_.pool_count = N;
    stack_.push_back(&iteration_);
  }
  ~View() {
    for (detail::PoolBase* p : all_) --p->locks;
    OSSA_ASSERT(!stack_.empty() && stack_.back() == &iteration_, "views must end in reverse order of creation");
    stack_.pop_back();
  }
  View(const View&) = delete;
  View& operator=(const View&) = delete;

  iterator begin() { iterator it(this, lead_->size()); it.settle(); return it; }
  iterator end() { return iterator(this, 0); }

  /// Calls fn(Entity, C&...) or fn(C&...) for each entity, same order and rules as the loop.
  template <class Fn>
  void each(Fn&& fn) {
    for (iterator it = begin(); it != end(); ++it) {
      if constexpr (std::is_invocable_v<Fn&, Entity, C&...>)
        std::apply(fn, *it);
      else
        std::apply([&](Entity, C&... c) { fn(c...); }, *it);
    }
  }

  /// Upper bound of the number of entities visited (the lead pool's size).
  std::size_t sizeHint() const { return lead_->size(); }
  /// True when e has every C.
  bool contains(Entity e) const { return all(e); }

 private:
  bool all(Entity e) const {
    for (const detail::PoolBase* p : all_)
      if (!p->contains(e)) return false;
    return true;
  }
  value_type fetch(Entity e) const {
    return value_type(e, std::get<detail::Pool<std::remove_const_t<C>>*>(pools_)->get(e)...);
  }

  Pools pools_;
  std::array<detail::PoolBase*, N> all_{};
  const detail::PoolBase* lead_ = nullptr;
  detail::Iteration iteration_;
  std::vector<detail::Iteration*>& stack_;
};

}  // namespace ossa
