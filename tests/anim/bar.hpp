#pragma once
// The 2-joint bar: bone0 at the origin, bone1 at (0,1,0); six vertices at
// x = -0.25 / +0.25 and y = 0 (bone0), 1 (half each), 2 (bone1), normals +X.
#include "anim/fixtures.hpp"

namespace ossa::test {

inline SkeletonData barSkeleton() {
  return makeSkeletonData({"bone0", "bone1"}, {-1, 0}, {trs({0, 0, 0}), trs({0, 1, 0})});
}

inline MeshData barMesh() {
  MeshData m;
  m.name = "bar";
  for (float y : {0.0f, 1.0f, 2.0f})
    for (float x : {-0.25f, 0.25f}) {
      m.positions.push_back({x, y, 0});
      m.normals.push_back({1, 0, 0});
      m.uvs.push_back({0, 0});
      if (y == 0.0f) { m.joints.push_back({0, 0, 0, 0}); m.weights.push_back({1, 0, 0, 0}); }
      if (y == 1.0f) { m.joints.push_back({0, 1, 0, 0}); m.weights.push_back({0.5f, 0.5f, 0, 0}); }
      if (y == 2.0f) { m.joints.push_back({1, 0, 0, 0}); m.weights.push_back({1, 0, 0, 0}); }
    }
  m.skin.joints = {0, 1};
  m.skin.inverse_bind = {mat4(1), glm::translate(mat4(1), vec3(0, -1, 0))};
  m.max_influences = 2;
  return m;
}

/// bone1 rotates 0 -> 90 degrees about +Z over [0, 1].
inline ClipData bendClip(float from = 0, float to = 90, std::string name = "bend") {
  ClipData c;
  c.name = std::move(name);
  c.start = 0;
  c.end = 1;
  c.tracks.push_back(rotationTrack("bone1", rotations({0, 1}, {from, to}, {0, 0, 1})));
  return c;
}

}  // namespace ossa::test
