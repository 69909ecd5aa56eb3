// Levels of detail measured in posed vertices (mesh_lod.hpp): the twisted
// arm (tests/data/twisted_arm.dae), whose rings are collinear in the bind pose, keeps its
// twist at t = 1 with LOD on. Each level's error bound must cover how far the full mesh's
// posed vertices lie from that level's posed surface, measured here by brute force.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "ossa/anim/dual_quat_skinning_job.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/mesh_lod.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "ossa/render/skin_palette.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

std::string twistedArm() { return std::string(OSSA_SOURCE_DIR) + "/tests/data/twisted_arm.dae"; }

constexpr int kSteps = 24;

/// Distance from p to triangle abc (sampled densely: independent of the library's closest-point
/// code). It exceeds the exact distance by at most the longest edge / kSteps.
float distanceToTriangle(vec3 p, vec3 a, vec3 b, vec3 c) {
  float best = std::numeric_limits<float>::max();
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; i + j <= kSteps; ++j) {
      const float u = float(i) / kSteps, v = float(j) / kSteps;
      best = std::min(best, glm::length(p - (a + u * (b - a) + v * (c - a))));
    }
  return best;
}

/// Level `k`'s triangles in the MeshData's vertex numbering.
std::vector<std::uint32_t> levelIndices(const MeshLod& lod, int k) {
  const gpu::IndexRange r = lod.gpu.levels.at(std::size_t(k));
  std::vector<std::uint32_t> out(lod.gpu.indices.begin() + r.first, lod.gpu.indices.begin() + r.first + r.count);
  for (std::uint32_t& i : out) i = lod.gpu.vertex_order[i];
  return out;
}

struct Posed {
  std::shared_ptr<const ModelResources> model;
  World world;
  Entity root;
};

/// The arm spawned at t = 1 (180 degrees of twist) under dual-quaternion skinning.
void poseArm(gpu::Gpu& gpu, Posed& p) {
  auto asset = test::importFile(twistedArm());
  ASSERT_TRUE(asset.ok()) << asset.error().str();
  auto model = createModelResources(gpu, std::move(*asset));
  ASSERT_TRUE(model.ok()) << model.error().str();
  p.model = *model;
  ASSERT_FALSE(p.model->clips.empty());
  p.root = spawnCharacter(p.world, p.model, Trs{}, p.model->clips.front());
  p.world.get<AnimationPlayer>(p.root).time = 1.0f;
  setSkinningMethod(p.world, SkinningMethod::dual_quaternion);
  updateScene(p.world, 0.0f);
}

TEST(LodPose, EachLevelsErrorCoversTheTwistedArmsPosedDeviation) {
  OSSA_REQUIRE_GPU(gpu);
  Posed p;
  poseArm(*gpu, p);
  if (HasFatalFailure()) return;
  const SkinnedMesh* sm = nullptr;
  for (auto [e, m] : p.world.view<const SkinnedMesh>()) {
    (void)e;
    sm = &m;
  }
  ASSERT_TRUE(sm && sm->data);
  const MeshData& mesh = *sm->data;
  std::vector<vec3> posed(mesh.positions.size());
  anim::DualQuatSkinningJob job = anim::DualQuatSkinningJob::forMesh(mesh);
  job.normals = {};
  job.palette = sm->dq_palette;
  job.out_positions = posed;
  ASSERT_TRUE(job.run());
  const MeshLod lod = buildMeshLod(mesh);  // the same levels (the poses change errors, not triangles)
  ASSERT_GE(lod.levels, 2) << "the tube simplifies";
  ASSERT_EQ(int(p.model->lod.levels), lod.levels);
  for (int k = 1; k < lod.levels; ++k) {
    const std::vector<std::uint32_t> idx = levelIndices(lod, k);
    float worst = 0.0f, longest = 0.0f;
    for (std::size_t t = 0; t < idx.size(); t += 3)
      for (std::size_t e = 0; e < 3; ++e)
        longest = std::max(longest, glm::length(posed[idx[t + e]] - posed[idx[t + (e + 1) % 3]]));
    for (const std::uint32_t v : mesh.indices) {
      float d = std::numeric_limits<float>::max();
      for (std::size_t t = 0; t < idx.size(); t += 3)
        d = std::min(d, distanceToTriangle(posed[v], posed[idx[t]], posed[idx[t + 1]], posed[idx[t + 2]]));
      worst = std::max(worst, d);
    }
    std::printf("twisted arm level %d: %zu triangles, posed deviation %.4f, error bound %.4f\n", k, idx.size() / 3,
                double(worst), double(p.model->lod.error[std::size_t(k)]));
    // The sampling's own overestimate: a level that drops whole rings has long triangles.
    EXPECT_LE(worst, p.model->lod.error[std::size_t(k)] + 1e-3f + longest / kSteps) << "level " << k;
  }
}

TEST(LodPose, TheTwistedArmLooksTheSameWithLodOnAtTheDocsCamera) {
  OSSA_REQUIRE_GPU(gpu);
  Posed p;
  poseArm(*gpu, p);
  if (HasFatalFailure()) return;
  // docs/animation.md's picture: --camera 30,15,3.2 --size 400x400.
  Orbit orbit = Orbit::framing(posedBounds(p.world));
  orbit.yaw = glm::radians(30.0f);
  orbit.pitch = glm::radians(15.0f);
  orbit.distance = 3.2f;
  SceneRenderer renderer;
  RenderSettings on, off;
  off.lod = false;
  gpu::ImageRgba8 img_on, img_off;
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, p.world, orbit.camera(), 400, 400, &img_off, off).ok());
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, p.world, orbit.camera(), 400, 400, &img_on, on).ok());
  const std::uint32_t level = [&] {
    for (std::uint32_t k = 0; k < kMaxLodLevels; ++k)
      if (renderer.crowdStats().per_level[k]) return k;
    return 99u;
  }();
  test::dump(img_on, "twisted_arm_lod_on");
  int differing = 0, covered = 0;
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; ++x) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(img_on.at(x, y)[c]) - int(img_off.at(x, y)[c])));
      differing += d > 24 ? 1 : 0;
      covered += img_off.at(x, y)[0] > 60 ? 1 : 0;
    }
  std::printf("twisted arm, LOD on: level %u, %d of %d covered pixels differ\n", level, differing, covered);
  EXPECT_GT(covered, 4000) << "the arm is on screen";
  EXPECT_LE(differing, covered / 100) << "drawn at level " << level;
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
