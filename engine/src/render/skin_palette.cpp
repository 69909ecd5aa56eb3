#include "ossa/render/skin_palette.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ossa/anim/dual_quat_skinning_job.hpp"
#include "ossa/anim/skinning_job.hpp"

namespace ossa {
namespace {

void appendPairs(const SkinnedMesh& mesh, const DualQuat& world, std::vector<mat4>& out) {
  const std::size_t n = mesh.dq_palette.size();
  for (std::size_t i = 0; i < n; i += 2) {
    const DualQuat a = world * mesh.dq_palette[i];
    const DualQuat b = i + 1 < n ? world * mesh.dq_palette[i + 1] : DualQuat{};
    out.push_back(mat4(a.real, a.dual, b.real, b.dual));
  }
}

/// s when the 3x3 part of `k` is s * identity (within 1e-5 of s), else NaN.
float uniformScale(const mat4& k) {
  const float s = (k[0].x + k[1].y + k[2].z) / 3.0f;
  const mat3 d = mat3(k) - mat3(s);
  float off = 0.0f;
  for (int c = 0; c < 3; ++c) off = std::max(off, std::max(std::abs(d[c].x), std::max(std::abs(d[c].y), std::abs(d[c].z))));
  return off <= 1e-5f * std::max(std::abs(s), 1e-6f) ? s : std::numeric_limits<float>::quiet_NaN();
}

void appendScaled(const SkinnedMesh& mesh, const mat4& world, std::vector<mat4>& out) {
  mat4 rot(1.0f);
  if (!splitRotation(world, rot)) rot = glm::translate(mat4(1.0f), vec3(world[3]));
  const DualQuat wq = dualQuatFromRigid(rot);
  mat4 rest = glm::inverse(rot) * world;  // [K | 0]: identity for a rigid world
  rest[3] = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  const float s = uniformScale(rest);
  const bool uniform = std::isfinite(s);
  for (std::size_t i = 0; i < mesh.dq_palette.size(); ++i) {
    DualQuat q = mesh.dq_palette[i];
    mat4 scale = mesh.dq_scaled ? mesh.dq_scale[i] : mat4(1.0f);
    if (uniform) {  // rot * s * (R S p) = rot * [R, s t] * (s S) p: exact after blending too
      q.dual *= s;
      for (int c = 0; c < 4; ++c) scale[c] = vec4(s * vec3(scale[c]), scale[c].w);
    } else {  // exact per joint; blended, the conjugated scale parts are an approximation
      const mat4 r = rigidFromDualQuat(q);
      scale = glm::inverse(r) * rest * r * scale;
    }
    const DualQuat p = wq * q;
    out.push_back(scale);
    out.push_back(mat4(p.real, p.dual, vec4(0.0f), vec4(0.0f)));
  }
}

}  // namespace

gpu::PaletteLayout appendGpuPalette(const SkinnedMesh& mesh, const mat4& world, std::vector<mat4>& out) {
  const bool dq = mesh.skinning == SkinningMethod::dual_quaternion && !mesh.palette.empty() &&
                  mesh.dq_palette.size() == mesh.palette.size() && mesh.dq_scale.size() == mesh.palette.size();
  if (!dq) {
    for (const mat4& p : mesh.palette) out.push_back(world * p);
    return gpu::PaletteLayout::matrices;
  }
  const bool world_rigid = isRigid(world);
  if (world_rigid && !mesh.dq_scaled) {
    appendPairs(mesh, dualQuatFromRigid(world), out);
    return gpu::PaletteLayout::dual_quaternions;
  }
  appendScaled(mesh, world, out);
  return gpu::PaletteLayout::dual_quaternions_scaled;
}

void setSkinningMethod(World& world, SkinningMethod m) {
  for (auto [e, mesh] : world.view<SkinnedMesh>()) {
    (void)e;
    mesh.skinning = m;
  }
}

const char* skinningMethodName(SkinningMethod m) {
  return m == SkinningMethod::dual_quaternion ? "dual-quaternion" : "linear";
}

bool parseSkinningMethod(const std::string& text, SkinningMethod& out) {
  if (text == "linear") out = SkinningMethod::linear;
  else if (text == "dual-quaternion") out = SkinningMethod::dual_quaternion;
  else return false;
  return true;
}

bool skinOnCpu(const SkinnedMesh& mesh, const anim::SkinningSpans& spans) {
  if (mesh.skinning == SkinningMethod::dual_quaternion) {
    const std::span<const mat4> scale = mesh.dq_scaled ? std::span<const mat4>(mesh.dq_scale) : std::span<const mat4>();
    return anim::DualQuatSkinningJob{spans, mesh.dq_palette, scale}.run();
  }
  return anim::SkinningJob{spans, mesh.palette}.run();
}

}  // namespace ossa
