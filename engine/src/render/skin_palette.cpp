#include "ossa/render/skin_palette.hpp"

#include <string>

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

void appendScaled(const SkinnedMesh& mesh, const mat4& world, bool world_rigid, std::vector<mat4>& out) {
  mat4 rot(1.0f);
  if (!world_rigid && !splitRotation(world, rot)) rot = mat4(1.0f);
  if (world_rigid) rot = world;
  const DualQuat wq = dualQuatFromRigid(rot);
  const mat4 rest = glm::inverse(rot) * world;  // identity for a rigid world
  for (std::size_t i = 0; i < mesh.dq_palette.size(); ++i) {
    const DualQuat& q = mesh.dq_palette[i];
    const mat4 scale = mesh.dq_scaled ? mesh.dq_scale[i] : mat4(1.0f);
    if (world_rigid) {
      out.push_back(scale);
    } else {
      const mat4 r = rigidFromDualQuat(q);
      out.push_back(glm::inverse(r) * rest * r * scale);
    }
    const DualQuat p = wq * q;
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
  appendScaled(mesh, world, world_rigid, out);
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

}  // namespace ossa
