#pragma once
// Small hand-checkable skeletons and clips for the animation tests.
#include <cmath>
#include <string>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"

namespace ossa::test {

inline quat axisAngle(float degrees, vec3 axis) { return glm::angleAxis(glm::radians(degrees), glm::normalize(axis)); }

/// A skeleton from names, parents and rest TRS (rest_matrix = toMatrix(rest)).
inline SkeletonData makeSkeletonData(std::vector<std::string> names, std::vector<std::int32_t> parents,
                                     std::vector<Trs> rest) {
  SkeletonData s;
  s.names = std::move(names);
  s.parents = std::move(parents);
  s.rest = std::move(rest);
  for (const Trs& t : s.rest) s.rest_matrix.push_back(toMatrix(t));
  s.is_joint.assign(s.names.size(), true);
  return s;
}

inline Trs trs(vec3 t, quat r = quat(1, 0, 0, 0), vec3 s = vec3(1)) { return Trs{t, r, s}; }

/// A rotation track from (time, degrees about axis) pairs.
inline Track<quat> rotations(std::vector<float> times, std::vector<float> degrees, vec3 axis,
                             Interpolation interp = Interpolation::linear) {
  Track<quat> t;
  t.times = std::move(times);
  for (float d : degrees) t.values.push_back(axisAngle(d, axis));
  t.interpolation = interp;
  return t;
}

inline JointTrack rotationTrack(std::string name, Track<quat> r) {
  JointTrack j;
  j.name = std::move(name);
  j.rotation = std::move(r);
  return j;
}

/// Angle in degrees between two rotations.
inline float angleBetween(quat a, quat b) {
  float d = std::fabs(glm::dot(glm::normalize(a), glm::normalize(b)));
  d = d > 1.0f ? 1.0f : d;
  return glm::degrees(2.0f * std::acos(d));
}

}  // namespace ossa::test
