// Dual-quaternion skinning on the GPU (the real skinned.vert SKINNING variants,
// read back) against the CPU reference DualQuatSkinningJob, on the
// sample and on every skinned file of the corpus, to 1e-5 of the model's size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "ossa/anim/dual_quat_skinning_job.hpp"
#include "ossa/anim/systems.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/render/camera.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "ossa/render/skin_palette.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

std::vector<vec3> cpuDualQuat(const SkinnedMesh& mesh) {
  std::vector<vec3> out(mesh.data->positions.size());
  anim::DualQuatSkinningJob job = anim::DualQuatSkinningJob::forMesh(*mesh.data);
  job.normals = {};
  job.palette = mesh.dq_palette;
  if (mesh.dq_scaled) job.scale = mesh.dq_scale;
  job.out_positions = out;
  EXPECT_TRUE(job.run());
  return out;
}

struct Compared {
  int meshes = 0;
  float moved = 0.0f;  // how far the CPU result is from the bind pose: not vacuous when > 0
};

/// CPU vs GPU for every mesh of `world`, placed by `world_m` on the GPU side
/// (a uniform scale, so the CPU side is world_m * cpu exactly).
Compared compareMeshes(gpu::Gpu& gpu, World& world, float size, const mat4& world_m, const std::string& what) {
  Compared c;
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) {
    (void)e;
    if (mesh.palette.empty()) continue;
    std::vector<mat4> packed;
    const gpu::PaletteLayout layout = appendGpuPalette(mesh, world_m, packed);
    EXPECT_NE(layout, gpu::PaletteLayout::matrices) << what;
    const auto cpu = cpuDualQuat(mesh);
    auto gpu_pos = gpu.skinOnGpu(mesh.mesh, packed, layout);
    EXPECT_TRUE(gpu_pos) << gpu_pos.error().str();
    if (!gpu_pos) return c;
    EXPECT_EQ(gpu_pos->size(), cpu.size());
    float worst = 0.0f;
    for (std::size_t i = 0; i < cpu.size() && i < gpu_pos->size(); ++i) {
      worst = std::max(worst, glm::length(vec3(world_m * vec4(cpu[i], 1.0f)) - (*gpu_pos)[i]));
      const vec3 bind = vec3(mesh.data->skin.bind_shape * vec4(mesh.data->positions[i], 1.0f));
      c.moved = std::max(c.moved, glm::length(cpu[i] - bind));
    }
    EXPECT_LE(worst, 1e-5f * size) << what << " mesh " << mesh.data->name << " layout " << int(layout);
    ++c.meshes;
  }
  return c;
}

/// One model at `times` (seconds after its first clip's start; the rest pose when it has no clip).
Compared compareModel(gpu::Gpu& gpu, const std::shared_ptr<const ModelResources>& model, std::vector<float> times,
                      const std::string& what, const mat4& world_m = mat4(1.0f)) {
  const float size = std::max(model->bind_bounds.radius() * 2.0f, 1e-3f);
  auto clip = model->clips.empty() ? nullptr : model->clips.front();
  Compared all;
  for (float t : times) {
    World world;
    Entity root = spawnCharacter(world, model, Trs{}, clip);
    setSkinningMethod(world, SkinningMethod::dual_quaternion);
    auto& player = world.get<AnimationPlayer>(root);
    if (clip) player.time = clip->start() + std::min(t, clip->duration());
    player.playing = false;
    updateScene(world, 0.0f);
    const Compared c = compareMeshes(gpu, world, size, world_m, what + " t=" + std::to_string(t));
    all.meshes += c.meshes;
    all.moved = std::max(all.moved, c.moved);
  }
  return all;
}

std::shared_ptr<const ModelResources> load(gpu::Gpu& gpu, const std::filesystem::path& p) {
  auto asset = test::importFile(p);
  if (!asset) return nullptr;
  auto model = createModelResources(gpu, std::move(*asset));
  return model ? *model : nullptr;
}

TEST(DualQuatGpu, MatchesCpuOnSampleCharacter) {
  OSSA_REQUIRE_GPU(gpu);
  auto model = load(*gpu, test::sampleCharacter());
  ASSERT_TRUE(model);
  const Compared rigid = compareModel(*gpu, model, {0.0f, 0.4f, 1.3f}, "sample");
  EXPECT_GT(rigid.meshes, 0);
  EXPECT_GT(rigid.moved, 0.0f) << "nothing moved: the comparison would be vacuous";
  // A scaled placement takes the layout with the scale part (PaletteLayout::dual_quaternions_scaled).
  const Compared scaled = compareModel(*gpu, model, {0.7f}, "sample x1.5", glm::scale(mat4(1.0f), vec3(1.5f)));
  EXPECT_GT(scaled.meshes, 0);
  test::expectNoValidationMessages(*gpu);
}

TEST(DualQuatGpu, MatchesCpuOnEverySkinnedCorpusFile) {
  if (!std::filesystem::exists(OSSA_CORPUS_DIR)) GTEST_SKIP() << "corpus not found at " << OSSA_CORPUS_DIR;
  OSSA_REQUIRE_GPU(gpu);
  std::vector<std::filesystem::path> files;
  for (const auto& f : std::filesystem::recursive_directory_iterator(OSSA_CORPUS_DIR)) {
    std::string ext = f.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    if (f.is_regular_file() && ext == ".dae") files.push_back(f.path());
  }
  std::sort(files.begin(), files.end());
  int skinned_files = 0;
  for (const auto& p : files) {
    auto model = load(*gpu, p);
    if (!model) continue;  // files the importer rejects are covered by the corpus tests
    const bool skinned = std::any_of(model->parts.begin(), model->parts.end(), [](const auto& part) {
      return part.mesh && !part.mesh->skin.rigid && !part.mesh->skin.joints.empty();
    });
    if (!skinned) continue;
    const std::string rel = std::filesystem::relative(p, OSSA_CORPUS_DIR).string();
    const Compared c = compareModel(*gpu, model, {0.1f, 0.5f, 0.9f}, rel);
    EXPECT_GT(c.meshes, 0) << rel;
    std::printf("[ dq gpu   ] %s: %d mesh comparisons, moved up to %.3g\n", rel.c_str(), c.meshes, double(c.moved));
    ++skinned_files;
  }
  EXPECT_GE(skinned_files, 8) << "the corpus has 10 files with a <skin>; most should import";
  test::expectNoValidationMessages(*gpu);
}

TEST(DualQuatGpu, PaletteUploadIsHalfTheBytes) {
  OSSA_REQUIRE_GPU(gpu);
  auto model = load(*gpu, test::sampleCharacter());
  ASSERT_TRUE(model);
  World world;
  for (int i = 0; i < 4; ++i) spawnCharacter(world, model, Trs{vec3(float(i), 0, 0)}, model->clips.front());
  updateScene(world, 0.0f);
  SceneRenderer renderer;
  const Camera camera;
  RenderSettings all;
  all.culling = false;  // every character's palette, in view or not
  const std::size_t linear = renderer.build(world, camera, 1.0f, all).palettes.size();
  setSkinningMethod(world, SkinningMethod::dual_quaternion);
  updateScene(world, 0.0f);
  const gpu::FrameDesc& f = renderer.build(world, camera, 1.0f, all);
  std::size_t joints = 0;
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) joints += mesh.palette.size(), (void)e;
  EXPECT_EQ(linear, joints);
  std::size_t half = 0;
  for (auto [e, mesh] : world.view<const SkinnedMesh>()) half += (mesh.palette.size() + 1) / 2, (void)e;
  EXPECT_EQ(f.palettes.size(), half);  // 32 bytes a joint, rounded up to a mat4 per mesh
  ASSERT_FALSE(f.draws.empty());
  EXPECT_EQ(f.draws[0].palette_layout, gpu::PaletteLayout::dual_quaternions);
  EXPECT_EQ(f.draws.size(), 1u) << "instancing still merges the characters";
  gpu::ImageRgba8 plain;
  EXPECT_TRUE(gpu->renderOffscreen(f, 64, 64, &plain).ok());
  // With shadows: the shadow pass's dual-quaternion variant as well.
  RenderSettings shadowed;
  shadowed.shadows = true;
  gpu::ImageRgba8 image;
  const Camera look = Orbit::framing(posedBounds(world)).camera();
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, world, look, 96, 96, &image, shadowed).ok());
  int lit = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) lit += image.at(x, y)[0] > 40 ? 1 : 0;
  EXPECT_GT(lit, 200) << "the characters are drawn";
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
