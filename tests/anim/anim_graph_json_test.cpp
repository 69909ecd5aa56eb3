// The graph's JSON reader: a good graph, and bad ones whose one-line error
// names the JSON pointer of what is wrong; a failed parse changes nothing.
#include "ossa/anim/anim_graph_json.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "anim/graph_fixture.hpp"
#include "ossa/anim/anim_graph_system.hpp"

namespace ossa {
namespace {

TEST(AnimGraphJson, ReadsEveryField) {
  test::GraphFixture fx;
  auto g = fx.graph(R"({
    "version": 1,
    "parameters": [{"name": "x", "min": -1, "max": 1}, {"name": "speed", "min": 0, "max": 4, "default": 1}],
    "initial": "plane",
    "states": [
      {"name": "line", "blend1d": {"parameter": "speed", "points": [{"clip": "idle", "at": 0}, {"clip": "walk", "at": 1.4, "rate": 1.5}]}},
      {"name": "plane", "loop": false, "blend2d": {"parameters": ["x", "speed"], "points": [
          {"clip": "idle", "at": [0, 0]}, {"clip": "walk", "at": [-1, 2]}, {"clip": "run", "at": [1, 2]}],
          "triangles": [[0, 1, 2]]},
       "layers": [{"clip": "wave", "mask": ["bone1"], "mode": "additive", "weight": 0.5}]}],
    "transitions": [{"from": "*", "to": "line", "conditions": [{"parameter": "x", "op": "!=", "value": 0}],
                     "at_end": true, "duration": 0.3, "sync": true}]})");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->initial, 1);
  EXPECT_FLOAT_EQ(g->parameters[1].default_value, 1.0f);
  EXPECT_FLOAT_EQ(g->parameters[0].default_value, -1.0f) << "the default default is min";
  const GraphMotion& line = g->states[0].motion;
  EXPECT_EQ(line.kind, MotionKind::blend1d);
  EXPECT_EQ(line.parameters[0], 1);
  EXPECT_FLOAT_EQ(line.points[1].rate, 1.5f);
  const GraphState& plane = g->states[1];
  EXPECT_FALSE(plane.motion.loop);
  EXPECT_EQ(plane.motion.kind, MotionKind::blend2d);
  ASSERT_EQ(plane.motion.triangles.size(), 1u);
  EXPECT_EQ(plane.motion.triangles[0], (anim::BlendTriangle{0, 2, 1})) << "made counter-clockwise";
  EXPECT_EQ(plane.layers[0].mode, LayerMode::additive);
  EXPECT_EQ(plane.layers[0].mask, (std::vector<float>{0, 1}));
  const GraphTransition& t = g->transitions[0];
  EXPECT_EQ(t.from, -1);
  EXPECT_EQ(t.conditions[0].op, CompareOp::not_equal);
  EXPECT_TRUE(t.at_end && t.sync);
  EXPECT_FLOAT_EQ(t.duration, 0.3f);
  EXPECT_EQ(g->slot_count, 6u) << "plane (3 + 1 clips) crossfading into line (2)";
}

struct BadGraph {
  const char* text;
  const char* error;  // Error::str()
};

const BadGraph kBad[] = {
    {R"({"states": [{"name": "a", "clip": "runn"}]})",
     "test.graph.json: /states/0/clip: no clip named 'runn' (clips: idle, walk, run, wave)"},
    {R"({"states": [{"name": "a", "clip": "walk"}], "transitions": [{"from": "a", "to": "b"}]})",
     "test.graph.json: /transitions/0/to: no state named 'b' (states: a)"},
    {R"({"states": [{"name": "a", "blend1d": {"parameter": "sped", "points": [{"clip": "walk", "at": 0}]}}],
        "parameters": [{"name": "speed", "min": 0, "max": 1}]})",
     "test.graph.json: /states/0/blend1d/parameter: no parameter named 'sped' (parameters: speed)"},
    {R"({"states": [{"name": "a", "clip": 3}]})", "test.graph.json: /states/0/clip: expected a clip name, not number"},
    {R"({"states": [{"name": "a", "clip": "walk", "loop": "yes"}]})",
     "test.graph.json: /states/0/loop: expected true or false, not string"},
    {R"({"states": [{"name": "a", "clip": "walk", "clpi": 1}]})",
     "test.graph.json: /states/0/clpi: unknown field 'clpi' (fields: name, clip, blend1d, blend2d, loop, layers)"},
    {R"({"states": [{"name": "a", "clip": "walk", "blend1d": {}}]})",
     "test.graph.json: /states/0: needs exactly one of 'clip', 'blend1d' and 'blend2d'"},
    {R"({"parameters": [{"name": "s", "min": 0, "max": 1}], "states": [{"name": "a", "blend1d": {"parameter": "s",
        "points": [{"clip": "walk", "at": 1}, {"clip": "run", "at": 1}]}}]})",
     "test.graph.json: /states/0/blend1d/points/1/at: duplicate point (the same as point 0)"},
    {R"({"parameters": [{"name": "s", "min": 0, "max": 1}], "states": [{"name": "a", "blend1d": {"parameter": "s",
        "points": [{"clip": "walk", "at": 1}, {"clip": "run", "at": 0}]}}]})",
     "test.graph.json: /states/0/blend1d/points/1/at: points must be in increasing order"},
    {R"({"parameters": [{"name": "x", "min": 0, "max": 1}, {"name": "y", "min": 0, "max": 1}],
        "states": [{"name": "a", "blend2d": {"parameters": ["x", "y"],
        "points": [{"clip": "walk", "at": [0, 0]}, {"clip": "run", "at": [1, 1]}, {"clip": "idle", "at": [2, 2]}]}}]})",
     "test.graph.json: /states/0/blend2d/points: degenerate triangulation: the points are all on one line"},
    {R"({"parameters": [{"name": "x", "min": 0, "max": 1}, {"name": "y", "min": 0, "max": 1}],
        "states": [{"name": "a", "blend2d": {"parameters": ["x", "y"], "triangles": [[0, 1, 5]],
        "points": [{"clip": "walk", "at": [0, 0]}, {"clip": "run", "at": [1, 0]}, {"clip": "idle", "at": [0, 1]}]}}]})",
     "test.graph.json: /states/0/blend2d/triangles/0: point index 5 out of range"},
    {R"({"parameters": [{"name": "s", "min": 0, "max": 1e999}], "states": [{"name": "a", "clip": "walk"}]})",
     "test.graph.json:1: number overflow parsing '1e999'"},  // nlohmann refuses the number itself
    {R"({"parameters": [{"name": "s", "min": 0, "max": 1e300}], "states": [{"name": "a", "clip": "walk"}]})",
     "test.graph.json: /parameters/0/max: not a finite number"},
    {R"({"parameters": [{"name": "s", "min": 1, "max": 0}], "states": [{"name": "a", "clip": "walk"}]})",
     "test.graph.json: /parameters/0: min and max must be finite with min < max"},
    {R"({"states": [{"name": "a", "clip": "walk"}, {"name": "a", "clip": "run"}]})",
     "test.graph.json: /states/1/name: a second state named 'a'"},
    {R"({"states": []})", "test.graph.json: /states: no states"},
    {R"({"states": [{"name": "a", "clip": "walk", "layers": [{"clip": "wave", "mask": "spine"}]}]})",
     "test.graph.json: /states/0/layers/0/mask: no joint named 'spine' (joints: bone0, bone1)"},
    {R"({"states": [{"name": "a", "clip": "walk", "layers": [{"clip": "wave", "weight": 2}]}]})",
     "test.graph.json: /states/0/layers/0/weight: weight outside [0, 1]"},
    {R"({"states": [{"name": "a", "clip": "walk"}, {"name": "b", "clip": "run"}],
        "transitions": [{"from": "a", "to": "b", "conditions": [{"parameter": "a", "op": "=>", "value": 1}]}],
        "parameters": [{"name": "a", "min": 0, "max": 1}]})",
     "test.graph.json: /transitions/0/conditions/0/op: op '=>' is none of > < >= <= == !="},
    {R"({"states": [{"name": "a", "clip": "walk"}, {"name": "b", "clip": "run"}],
        "transitions": [{"from": "a", "to": "b", "duration": -1}]})",
     "test.graph.json: /transitions/0/duration: duration outside [0, 60] seconds"},
    {R"({"states": [{"name": "a", "clip": "walk"}], "version": 2})", "test.graph.json: /version: only version 1 is known"},
    {R"([1, 2])", "test.graph.json: /: expected an object, not array"},
};

TEST(AnimGraphJson, ErrorsNameTheJsonPointer) {
  test::GraphFixture fx;
  for (const BadGraph& bad : kBad) {
    auto r = fx.parse(bad.text);
    ASSERT_FALSE(r.ok()) << bad.text;
    if (bad.error) {
      EXPECT_EQ(r.error().str(), bad.error);
    }
    EXPECT_EQ(r.error().str().find('\n'), std::string::npos) << "one line";
  }
}

TEST(AnimGraphJson, AbsurdCountsAreLimits) {
  test::GraphFixture fx;
  std::string points;
  for (int i = 0; i < 65; ++i) points += (i ? "," : "") + std::string(R"({"clip": "walk", "at": )") + std::to_string(i) + "}";
  auto r = fx.parse(R"({"parameters": [{"name": "s", "min": 0, "max": 1}], "states": [{"name": "a",
                        "blend1d": {"parameter": "s", "points": [)" + points + "]}}]}");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::limit);
  EXPECT_EQ(r.error().str(), "test.graph.json: /states/0/blend1d/points: more than 64 entries");
}

TEST(AnimGraphJson, MoreClipsAtOnceThanAnEntityPlaysIsAnError) {
  test::GraphFixture fx;
  // 2 + 3 layers of 2 = 8 clips; crossfading into the 2-clip state needs 10.
  const std::string blend = R"("blend1d": {"parameter": "s", "points": [{"clip": "walk", "at": 0}, {"clip": "run", "at": 1}]})";
  const std::string layer = "{" + blend + "}";
  auto r = fx.parse(R"({"parameters": [{"name": "s", "min": 0, "max": 1}], "states": [
      {"name": "big", )" + blend + R"(, "layers": [)" + layer + "," + layer + "," + layer + R"(]},
      {"name": "small", )" + blend + R"(}],
      "transitions": [{"from": "big", "to": "small"}]})");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::limit);
  EXPECT_EQ(r.error().str(),
            "test.graph.json: /transitions/0: crossfading 'big' into 'small' plays 10 clips at once; an entity "
            "plays at most 9 (its player and 8 layers)");
}

TEST(AnimGraphJson, SyntaxErrorsGiveTheLine) {
  test::GraphFixture fx;
  auto r = fx.parse("{\n  \"states\": [\n    {\"name\": \"a\",, }\n  ]\n}");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::parse);
  EXPECT_EQ(r.error().line, 3);
  EXPECT_EQ(r.error().str().rfind("test.graph.json:3: ", 0), 0u) << r.error().str();
}

TEST(AnimGraphJson, AFailedReloadLeavesTheInstanceAsItWas) {
  test::GraphFixture fx;
  auto good = fx.graph(R"({"parameters": [{"name": "speed", "min": 0, "max": 4}],
                           "states": [{"name": "a", "clip": "walk"}, {"name": "b", "clip": "run"}]})");
  ASSERT_TRUE(good);
  AnimGraphInstance inst = makeAnimGraphInstance(good);
  setParameter(inst, "speed", 2.0f);
  advanceAnimGraph(inst, 0.3f);
  const AnimGraphInstance before = inst;
  auto bad = fx.parse(R"({"parameters": [{"name": "speed", "min": 0, "max": 4}], "states": [{"name": "a", "clip": "wlak"}]})");
  ASSERT_FALSE(bad.ok());
  if (bad.ok()) replaceAnimGraph(inst, bad.value());  // what a hot reload does: only a good graph replaces
  EXPECT_EQ(inst.graph, before.graph);
  EXPECT_EQ(inst.parameters, before.parameters);
  EXPECT_EQ(inst.phases, before.phases);
  EXPECT_EQ(inst.state, before.state);
  EXPECT_EQ(good.use_count(), 3) << "the fixture's, the instance's and the copy's: nothing else holds it";
}

TEST(AnimGraphJson, LoadReadsAFileAndNamesAMissingOne) {
  test::GraphFixture fx;
  const std::string path = std::string(OSSA_BINARY_DIR) + "/anim_graph_json_test.graph.json";
  std::ofstream(path) << R"({"states": [{"name": "a", "clip": "walkk"}]})";
  auto r = loadAnimGraph(path, fx.clips, fx.skeleton);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().str(), path + ": /states/0/clip: no clip named 'walkk' (clips: idle, walk, run, wave)");
  auto missing = loadAnimGraph(path + ".none", fx.clips, fx.skeleton);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, Errc::io);
}

}  // namespace
}  // namespace ossa
