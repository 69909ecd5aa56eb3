#pragma once
// Clips on the 2-joint bar for the animation-graph tests: every clip turns
// bone1 from 0 to 90 degrees about +Z over its whole duration, so at the same
// normalised phase every clip gives the same pose.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "anim/bar.hpp"
#include "ossa/anim/anim_graph_json.hpp"
#include "ossa/anim/clip.hpp"

namespace ossa::test {

/// bone1 0 -> 90 degrees over [start, start + duration].
inline ClipData rampClip(std::string name, float start, float duration) {
  ClipData c;
  c.name = std::move(name);
  c.start = start;
  c.end = start + duration;
  c.tracks.push_back(rotationTrack("bone1", rotations({c.start, c.end}, {0, 90}, {0, 0, 1})));
  return c;
}

struct GraphFixture {
  SkeletonData skeleton = barSkeleton();
  /// idle 1.5 s, walk 1 s, run 2 s (starting at 3), wave 1 s.
  std::vector<std::shared_ptr<const AnimationClip>> clips = {
      bind(rampClip("idle", 0.0f, 1.5f)), bind(rampClip("walk", 0.0f, 1.0f)), bind(rampClip("run", 3.0f, 2.0f)),
      bind(rampClip("wave", 0.0f, 1.0f))};

  std::shared_ptr<const AnimationClip> bind(const ClipData& c) const {
    return std::make_shared<const AnimationClip>(AnimationClip::bind(c, skeleton).value());
  }
  const std::shared_ptr<const AnimationClip>& clip(std::string_view name) const {
    for (const auto& c : clips)
      if (c->name() == name) return c;
    return clips[0];
  }
  Result<std::shared_ptr<const AnimGraph>> parse(std::string_view text) const {
    return parseAnimGraph(text, "test.graph.json", clips, skeleton);
  }
  /// A graph that must parse (the test fails with the error otherwise).
  std::shared_ptr<const AnimGraph> graph(std::string_view text) const {
    auto r = parse(text);
    if (!r.ok()) ADD_FAILURE() << r.error().str();
    return r.ok() ? r.value() : nullptr;
  }
};

/// Normalised phase of a player's time in its clip.
inline float phaseOf(const AnimationPlayer& p) { return (p.time - p.clip->start()) / p.clip->duration(); }

}  // namespace ossa::test
