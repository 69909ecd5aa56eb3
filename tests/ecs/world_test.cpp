// World: entities, components, views, and the add/remove-during-iteration rules.
#include "ossa/ecs/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace ossa {
namespace {

struct Pos { float x = 0, y = 0; };
struct Vel { float dx = 0, dy = 0; };
struct Name { std::string text; };
struct Tag {};

TEST(Entity, CreateIsAliveDestroyIsNot) {
  World w;
  Entity a = w.create();
  Entity b = w.create();
  EXPECT_TRUE(w.alive(a));
  EXPECT_TRUE(w.alive(b));
  EXPECT_NE(a, b);
  EXPECT_EQ(w.size(), 2u);
  w.destroy(a);
  EXPECT_FALSE(w.alive(a));
  EXPECT_TRUE(w.alive(b));
  EXPECT_EQ(w.size(), 1u);
  EXPECT_FALSE(w.alive(kNullEntity));
  EXPECT_FALSE(w.alive(Entity{57, 0}));
}

TEST(Entity, GenerationPreventsAliasing) {
  World w;
  Entity old = w.create();
  w.add<Pos>(old, 1.0f, 2.0f);
  w.destroy(old);
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen{{old.index, old.generation}};
  for (int i = 0; i < 100; ++i) {
    Entity e = w.create();
    EXPECT_TRUE(seen.insert({e.index, e.generation}).second) << "id reused";
    EXPECT_NE(e, old);
    w.destroy(e);
  }
  Entity fresh = w.create();
  EXPECT_EQ(fresh.index, old.index);  // the slot is reused ...
  EXPECT_NE(fresh.generation, old.generation);  // ... under a new generation
  EXPECT_FALSE(w.alive(old));
  EXPECT_FALSE(w.has<Pos>(old));
  EXPECT_FALSE(w.has<Pos>(fresh));
  EXPECT_EQ(w.try_get<Pos>(old), nullptr);
  w.add<Pos>(fresh, 5.0f);
  EXPECT_EQ(w.try_get<Pos>(old), nullptr) << "a stale id must not see the new entity's components";
}

TEST(Components, AddGetTryGetHasRemove) {
  World w;
  Entity e = w.create();
  EXPECT_FALSE(w.has<Pos>(e));
  EXPECT_EQ(w.try_get<Pos>(e), nullptr);
  Pos& p = w.add<Pos>(e, 1.0f, 2.0f);  // aggregate init
  EXPECT_EQ(p.x, 1.0f);
  EXPECT_TRUE(w.has<Pos>(e));
  EXPECT_FALSE(w.has<Vel>(e));
  w.get<Pos>(e).y = 7.0f;
  EXPECT_EQ(w.try_get<Pos>(e)->y, 7.0f);
  const World& cw = w;
  EXPECT_EQ(cw.get<Pos>(e).y, 7.0f);
  w.emplace<Name>(e, std::string("hero"));
  EXPECT_EQ(w.get<Name>(e).text, "hero");
  EXPECT_TRUE(w.remove<Pos>(e));
  EXPECT_FALSE(w.remove<Pos>(e));
  EXPECT_FALSE(w.has<Pos>(e));
  EXPECT_TRUE(w.has<Name>(e));
  EXPECT_EQ(w.count<Pos>(), 0u);
}

TEST(Components, SwapAndPopKeepsOthersIntact) {
  World w;
  std::vector<Entity> es;
  for (int i = 0; i < 10; ++i) {
    es.push_back(w.create());
    w.add<Name>(es.back(), std::to_string(i));
  }
  w.remove<Name>(es[0]);
  w.remove<Name>(es[4]);
  w.destroy(es[9]);
  for (int i = 0; i < 10; ++i) {
    if (i == 0 || i == 4 || i == 9) {
      EXPECT_FALSE(w.has<Name>(es[i]));
      continue;
    }
    EXPECT_EQ(w.get<Name>(es[i]).text, std::to_string(i));
  }
  EXPECT_EQ(w.count<Name>(), 7u);
}

TEST(Components, DestroyRemovesAll) {
  World w;
  Entity e = w.create();
  w.add<Pos>(e);
  w.add<Vel>(e);
  w.add<Tag>(e);
  w.destroy(e);
  EXPECT_EQ(w.count<Pos>(), 0u);
  EXPECT_EQ(w.count<Vel>(), 0u);
  EXPECT_EQ(w.count<Tag>(), 0u);
}

TEST(View, VisitsExactlyTheEntitiesWithAll) {
  World w;
  std::set<std::uint32_t> expected;
  for (int i = 0; i < 20; ++i) {
    Entity e = w.create();
    w.add<Pos>(e, float(i));
    if (i % 3 == 0) {
      w.add<Vel>(e, 1.0f, 0.0f);
      expected.insert(e.index);
    }
  }
  std::set<std::uint32_t> got;
  for (auto [e, p, v] : w.view<Pos, Vel>()) {
    static_assert(std::is_same_v<decltype(p), Pos&>);
    static_assert(std::is_same_v<decltype(v), Vel&>);
    EXPECT_TRUE(got.insert(e.index).second);
    p.x += v.dx;
  }
  EXPECT_EQ(got, expected);
  for (std::uint32_t i : expected) EXPECT_EQ(w.get<Pos>(Entity{i, 0}).x, float(i) + 1.0f);
}

TEST(View, ConstAccessAndEach) {
  World w;
  for (int i = 0; i < 5; ++i) {
    Entity e = w.create();
    w.add<Pos>(e, float(i));
    w.add<Vel>(e, 2.0f);
  }
  for (auto [e, p, v] : w.view<Pos, const Vel>()) {
    static_assert(std::is_same_v<decltype(v), const Vel&>);
    p.y = v.dx;
  }
  float sum = 0;
  w.view<const Pos>().each([&](const Pos& p) { sum += p.y; });
  EXPECT_EQ(sum, 10.0f);
  int n = 0;
  w.view<Pos, Vel>().each([&](Entity e, Pos&, Vel&) { n += w.alive(e); });
  EXPECT_EQ(n, 5);
}

TEST(View, EmptyAndUnusedTypes) {
  World w;
  int n = 0;
  for (auto [e, t] : w.view<Tag>()) { (void)e; (void)t; ++n; }
  EXPECT_EQ(n, 0);
  w.add<Pos>(w.create());
  for (auto [e, p, t] : w.view<Pos, Tag>()) { (void)e; (void)p; (void)t; ++n; }
  EXPECT_EQ(n, 0);
}

// Rule: during iteration, the current entity may lose components or be destroyed.
TEST(ViewRules, RemovingOrDestroyingTheCurrentEntityIsSafe) {
  World w;
  std::vector<Entity> es;
  for (int i = 0; i < 50; ++i) {
    es.push_back(w.create());
    w.add<Pos>(es.back(), float(i));
    w.add<Vel>(es.back());
  }
  std::set<std::uint32_t> visited;
  for (auto [e, p, v] : w.view<Pos, Vel>()) {
    EXPECT_TRUE(visited.insert(e.index).second) << "visited twice";
    if (e.index % 2 == 0) w.remove<Pos>(e);
    else if (e.index % 3 == 0) w.destroy(e);
  }
  EXPECT_EQ(visited.size(), 50u);
  for (Entity e : es) {
    if (e.index % 2 == 0) EXPECT_FALSE(w.has<Pos>(e));
    else if (e.index % 3 == 0) EXPECT_FALSE(w.alive(e));
    else EXPECT_EQ(w.get<Pos>(e).x, float(e.index));
  }
}

// Rule: types no view iterates may be added/removed freely, on any entity.
TEST(ViewRules, OtherTypesAreFree) {
  World w;
  std::vector<Entity> es;
  for (int i = 0; i < 10; ++i) { es.push_back(w.create()); w.add<Pos>(es.back()); }
  for (auto [e, p] : w.view<Pos>()) {
    w.add<Name>(e, "n");
    w.add<Tag>(es[0] == e ? es[1] : es[0]) , w.remove<Tag>(es[0] == e ? es[1] : es[0]);
    Entity spawned = w.create();  // creating is fine too
    (void)spawned;
  }
  EXPECT_EQ(w.count<Name>(), 10u);
}

TEST(ViewRules, NestedViewsReadFreely) {
  World w;
  for (int i = 0; i < 4; ++i) w.add<Pos>(w.create(), float(i));
  float pairs = 0;
  for (auto [a, pa] : w.view<const Pos>())
    for (auto [b, pb] : w.view<const Pos>())
      if (a != b) pairs += pa.x * pb.x;
  EXPECT_EQ(pairs, 2 * (0 * 1 + 0 * 2 + 0 * 3 + 1 * 2 + 1 * 3 + 2 * 3));
}

using ViewRulesDeathTest = ::testing::Test;

TEST_F(ViewRulesDeathTest, AddingAnIteratedTypeAborts) {
  EXPECT_DEATH(
      {
        World w;
        for (int i = 0; i < 3; ++i) w.add<Pos>(w.create());
        Entity other = w.create();
        for (auto [e, p] : w.view<Pos>()) { (void)e; (void)p; w.add<Pos>(other); }
      },
      "a live view is iterating");
}

TEST_F(ViewRulesDeathTest, AddingAnIteratedTypeInEachAborts) {
  EXPECT_DEATH(
      {
        World w;
        Entity a = w.create();
        w.add<Pos>(a);
        w.add<Vel>(w.create());
        w.view<Pos>().each([&](Pos&) { w.add<Vel>(a); w.add<Pos>(w.create()); });
      },
      "a live view is iterating");
}

TEST_F(ViewRulesDeathTest, RemovingAnotherEntitysIteratedComponentAborts) {
  EXPECT_DEATH(
      {
        World w;
        std::vector<Entity> es;
        for (int i = 0; i < 3; ++i) { es.push_back(w.create()); w.add<Pos>(es.back()); w.add<Vel>(es.back()); }
        for (auto [e, p, v] : w.view<Pos, const Vel>()) { (void)p; (void)v; w.remove<Vel>(e == es[0] ? es[1] : es[0]); }
      },
      "only the current entity");
}

TEST_F(ViewRulesDeathTest, DestroyingAnotherEntityAborts) {
  EXPECT_DEATH(
      {
        World w;
        Entity a = w.create();
        Entity b = w.create();
        w.add<Pos>(a);
        w.add<Pos>(b);
        for (auto [e, p] : w.view<Pos>()) { (void)p; w.destroy(e == a ? b : a); }
      },
      "only the current entity");
}

TEST(ViewRules, LocksEndWithTheLoop) {
  World w;
  Entity a = w.create();
  w.add<Pos>(a);
  for (auto [e, p] : w.view<Pos>()) { (void)e; (void)p; }
  w.add<Pos>(w.create());  // fine after the loop
  { auto v = w.view<Pos>(); (void)v.sizeHint(); }
  w.add<Pos>(w.create());
  EXPECT_EQ(w.count<Pos>(), 3u);
}

using WorldDeathTest = ::testing::Test;

TEST_F(WorldDeathTest, GetMissingComponentAborts) {
  EXPECT_DEATH({ World w; Entity e = w.create(); (void)w.get<Pos>(e); }, "lacks this component");
}
TEST_F(WorldDeathTest, AddTwiceAborts) {
  EXPECT_DEATH({ World w; Entity e = w.create(); w.add<Pos>(e); w.add<Pos>(e); }, "already has");
}
TEST_F(WorldDeathTest, DeadEntityAborts) {
  EXPECT_DEATH({ World w; Entity e = w.create(); w.destroy(e); w.add<Pos>(e); }, "dead entity");
  EXPECT_DEATH({ World w; Entity e = w.create(); w.destroy(e); w.destroy(e); }, "dead entity");
  EXPECT_DEATH({ World w; Entity e = w.create(); w.destroy(e); (void)w.remove<Pos>(e); }, "dead entity");
  EXPECT_DEATH({ World w; Entity e = w.create(); w.add<Pos>(e); w.destroy(e); (void)w.get<Pos>(e); }, "is dead or lacks");
}

}  // namespace
}  // namespace ossa
