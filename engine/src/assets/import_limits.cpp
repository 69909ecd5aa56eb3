// ImportLimits: the count checks every import goes through, and the cooperative deadline.
#include <string>

#include "ossa/assets/importer.hpp"

namespace ossa {

Deadline Deadline::after(double seconds) {
  Deadline d;
  if (!(seconds > 0.0)) return d;
  d.limited_ = true;
  d.at_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  return d;
}

Error limitError(std::string_view what, std::uint64_t count, std::string_view limit, std::uint64_t value) {
  return makeError(Errc::limit, "the model has " + std::to_string(count) + " " + std::string(what) +
                                    ", over the limit " + std::string(limit) + " = " + std::to_string(value));
}

namespace {

struct Counts {
  std::uint64_t vertices = 0, triangles = 0, joints = 0, clips = 0, keys = 0;
};

Counts count(const ModelAsset& asset) {
  Counts c;
  for (const MeshData& m : asset.meshes) {
    c.vertices += m.vertexCount();
    c.triangles += m.triangleCount();
  }
  for (bool j : asset.skeleton.is_joint) c.joints += j ? 1 : 0;
  c.clips = asset.clips.size();
  for (const ClipData& clip : asset.clips)
    for (const JointTrack& t : clip.tracks) c.keys += t.translation.times.size() + t.rotation.times.size() + t.scale.times.size();
  return c;
}

}  // namespace

Status checkImportLimits(const ModelAsset& asset, const ImportLimits& limits) {
  const Counts c = count(asset);
  const struct {
    const char* what;
    std::uint64_t count;
    const char* limit;
    std::uint64_t value;
  } checks[] = {
      {"vertices", c.vertices, "max_vertices", limits.max_vertices},
      {"triangles", c.triangles, "max_triangles", limits.max_triangles},
      {"joints", c.joints, "max_joints", limits.max_joints},
      {"clips", c.clips, "max_clips", limits.max_clips},
      {"keyframes", c.keys, "max_keys", limits.max_keys},
  };
  for (const auto& k : checks)
    if (k.value > 0 && k.count > k.value) return limitError(k.what, k.count, k.limit, k.value);
  return {};
}

}  // namespace ossa
