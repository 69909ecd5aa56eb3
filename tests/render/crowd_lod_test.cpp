// Culling and levels of detail on real frames (lavapipe): a crowd of the sample
// on a grid, the whole grid in view, rendered with LOD on and off. The nearest
// row must look the same within 2 % mean absolute error, also with the shading level of detail
// under the studio environment (the
// 1000-character figure is BM_Crowd in bench_skinning), coarser levels must
// really be drawn (never a welded one by the colour pass), and GPU skinning still reads back in the mesh's vertex order.
#include <gtest/gtest.h>

#include <cmath>

#include "ossa/render/camera.hpp"
#include "ossa/render/culling.hpp"
#include "ossa/render/environment.hpp"
#include "ossa/render/mesh_lod.hpp"
#include "ossa/render/scene_renderer.hpp"
#include "support/gpu_fixture.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};

double meanAbsoluteError(const gpu::ImageRgba8& a, const gpu::ImageRgba8& b, const Box& box, double* covered) {
  double sum = 0.0;
  std::size_t n = 0, fg = 0;
  for (int y = std::max(box.y0, 0); y <= std::min(box.y1, a.height - 1); ++y)
    for (int x = std::max(box.x0, 0); x <= std::min(box.x1, a.width - 1); ++x, ++n) {
      for (int c = 0; c < 3; ++c) sum += std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c])) / 255.0;
      fg += b.at(x, y)[0] > 60 ? 1 : 0;  // the clear colour is (20, 23, 28)
    }
  *covered = n ? double(fg) / double(n) : 0.0;
  return n ? sum / (3.0 * double(n)) : 0.0;
}

/// The 16 x 16 grid of the sample, each character at its own time in the first clip, and the
/// camera that fits the grid's width; `front` is the nearest row.
struct Grid {
  static constexpr int kSide = 16, kWidth = 640, kHeight = 360;
  std::shared_ptr<const ModelResources> model;
  World world;
  std::vector<Entity> front;
  Camera camera;
};

void spawnGrid(Grid& g) {
  const float spacing = std::max(g.model->bind_bounds.extent().x, g.model->bind_bounds.extent().z) * 1.3f;
  for (int i = 0; i < Grid::kSide * Grid::kSide; ++i) {
    Trs place;
    const float column = float(i % Grid::kSide), row = float(i / Grid::kSide);
    place.translation = vec3((column - 7.5f) * spacing, 0.0f, (7.5f - row) * spacing);
    Entity root = spawnCharacter(g.world, g.model, place, g.model->clips.front());
    g.world.get<AnimationPlayer>(root).time = std::fmod(float(i) * 0.377f, g.model->clips.front()->duration());
    if (i < Grid::kSide) g.front.push_back(root);
  }
  updateScene(g.world, 0.0f);
  Orbit orbit = Orbit::framing(posedBounds(g.world), 0.8f, 0.0f, 0.35f);
  orbit.distance *= 0.62f;  // the grid's width fills the image
  g.camera = orbit.camera();
}

/// The sample character imported and uploaded with `upload`.
Result<std::shared_ptr<const ModelResources>> uploadSample(gpu::Gpu& gpu, const UploadOptions& upload = {}) {
  auto asset = test::importFile(test::sampleCharacter());
  if (!asset) return asset.error();
  return createModelResources(gpu, std::move(*asset), upload);
}

/// The pixel box around the bounding spheres of the grid's nearest row.
Box frontBox(Grid& g) {
  const mat4 vp = projectionMatrix(g.camera, float(Grid::kWidth) / float(Grid::kHeight)) * viewMatrix(g.camera);
  Box box;
  for (Entity e : g.front) {
    const Sphere s = characterBounds(g.world.get<Skeleton>(e), g.world.get<Transform>(e).world,
                                     g.world.get<CharacterLod>(e).skin_margin);
    for (int k = 0; k < 8; ++k) {
      const vec2 px = projectToPixel(vp, s.center + s.radius * vec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1),
                                     Grid::kWidth, Grid::kHeight);
      box = {std::min(box.x0, int(px.x)), std::min(box.y0, int(px.y)), std::max(box.x1, int(px.x)), std::max(box.y1, int(px.y))};
    }
  }
  return box;
}

TEST(CrowdLod, TheNearestRowLooksTheSameWithLodOnAndCoarserLevelsAreDrawn) {
  OSSA_REQUIRE_GPU(gpu);
  auto model = uploadSample(*gpu);
  ASSERT_TRUE(model.ok()) << model.error().str();
  Grid g;
  g.model = *model;
  spawnGrid(g);
  constexpr int kSide = Grid::kSide, kWidth = Grid::kWidth, kHeight = Grid::kHeight;
  SceneRenderer renderer;
  RenderSettings on, off;
  off.lod = off.culling = false;
  gpu::ImageRgba8 img_on, img_off;
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, g.world, g.camera, kWidth, kHeight, &img_off, off).ok());
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, g.world, g.camera, kWidth, kHeight, &img_on, on).ok());
  const CrowdStats stats = renderer.crowdStats();
  // The colour pass never draws a level with UV seams welded. The sample has none (its UV
  // poles are welded instead, MeshLod.UvPoles*); SceneRenderer.* tests the cap with some.
  const std::uint8_t color_levels = (*model)->lod.color_levels;
  EXPECT_EQ(int(color_levels), buildMeshLod(*(*model)->parts.at(0).mesh).first_welded);
  EXPECT_GE((*model)->lod.levels, 5);
  for (std::size_t k = color_levels; k < stats.per_level.size(); ++k) EXPECT_EQ(stats.per_level[k], 0u) << "level " << k;
  for (const gpu::DrawItem& d : renderer.build(g.world, g.camera, float(kWidth) / float(kHeight), on).draws)
    EXPECT_LT(d.lod, color_levels);
  test::dump(img_on, "crowd_lod_on");
  test::dump(img_off, "crowd_lod_off");

  EXPECT_EQ(stats.characters, std::uint32_t(kSide * kSide));
  EXPECT_EQ(stats.culled, 0u) << "the whole grid is in view";
  // With errors measured over the clip's poses and the colour pass on seam-kept levels only,
  // most of this grid is drawn at level 1 or coarser (docs/performance.md, "Crowds").
  std::uint32_t coarse = 0;
  for (std::size_t k = 1; k < stats.per_level.size(); ++k) coarse += stats.per_level[k];
  EXPECT_GT(coarse, std::uint32_t(kSide * kSide / 2)) << "most characters should be drawn at level 1 or coarser";
  EXPECT_NE(img_on.pixels, img_off.pixels) << "the coarser levels change some pixels";

  const Box box = frontBox(g);
  double covered = 0.0;
  const double mae = meanAbsoluteError(img_on, img_off, box, &covered);
  EXPECT_GT(covered, 0.2) << "the nearest row should cover its box (not a blank frame)";
  EXPECT_LE(mae, 0.02) << "nearest row, box " << box.x0 << "," << box.y0 << " - " << box.x1 << "," << box.y1;
  RecordProperty("near_row_mae", std::to_string(mae));
  test::expectNoValidationMessages(*gpu);
}

// The shading level of detail (RenderSettings::lod_shading_level, lit.frag's LOD_SHADING) under
// the studio environment, tone mapped as `ossa view` draws: levels 2 and coarser are shaded by the
// cheaper program (the frame differs from LOD with the full program everywhere), and the crowd
// still looks the same as with LOD off within 2 %, over the nearest row and the whole frame.
TEST(CrowdLod, TheShadingLevelOfDetailKeepsAStudioLitCrowdWithinTwoPercent) {
  OSSA_REQUIRE_GPU(gpu);
  ASSERT_TRUE(gpu->setEnvironment(environmentMaps(studioRadiance())).ok());
  auto model = uploadSample(*gpu);
  ASSERT_TRUE(model.ok()) << model.error().str();
  Grid g;
  g.model = *model;
  spawnGrid(g);
  SceneRenderer renderer;
  RenderSettings on, full, off;
  on.tonemap = full.tonemap = off.tonemap = gpu::Tonemap::neutral;
  full.lod_shading_level = 0;  // LOD with the full program everywhere
  off.lod = off.culling = false;
  gpu::ImageRgba8 img_on, img_full, img_off;
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, g.world, g.camera, Grid::kWidth, Grid::kHeight, &img_off, off).ok());
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, g.world, g.camera, Grid::kWidth, Grid::kHeight, &img_full, full).ok());
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, g.world, g.camera, Grid::kWidth, Grid::kHeight, &img_on, on).ok());
  EXPECT_EQ(renderer.build(g.world, g.camera, float(Grid::kWidth) / float(Grid::kHeight), on).lod_shading_level, 2);
  EXPECT_EQ(renderer.build(g.world, g.camera, float(Grid::kWidth) / float(Grid::kHeight), full).lod_shading_level,
            gpu::kNoLodShading);
  test::dump(img_on, "crowd_lod_shading_on");
  EXPECT_NE(img_on.pixels, img_full.pixels) << "levels 2 and coarser should be shaded by lit_lod";
  double covered = 0.0;
  const double near = meanAbsoluteError(img_on, img_off, frontBox(g), &covered);
  EXPECT_GT(covered, 0.2) << "the nearest row should cover its box (not a blank frame)";
  EXPECT_LE(near, 0.02);
  const double whole = meanAbsoluteError(img_on, img_off, Box{0, 0, Grid::kWidth - 1, Grid::kHeight - 1}, &covered);
  EXPECT_LE(whole, 0.02);
  RecordProperty("near_row_mae", std::to_string(near));
  RecordProperty("frame_mae", std::to_string(whole));
  test::expectNoValidationMessages(*gpu);
}

// A framed character is drawn at level 0, and level 0 keeps the full program: the same pixels
// as with the shading level of detail off. The same frame with FrameDesc::lod_shading_level 0
// (the LOD program for every draw) differs, so the comparison can fail.
TEST(CrowdLod, ACloseUpDrawsLevelZeroWithTheFullProgram) {
  OSSA_REQUIRE_GPU(gpu);
  ASSERT_TRUE(gpu->setEnvironment(environmentMaps(studioRadiance())).ok());
  auto model = uploadSample(*gpu);
  ASSERT_TRUE(model.ok()) << model.error().str();
  World world;
  spawnCharacter(world, *model, Trs{}, (*model)->clips.front());
  updateScene(world, 0.0f);
  const Camera camera = Orbit::framing(posedBounds(world), 0.8f, 0.0f, 0.35f).camera();
  SceneRenderer renderer;
  RenderSettings on, full;
  full.lod_shading_level = 0;
  gpu::ImageRgba8 img_on, img_full;
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, world, camera, 480, 480, &img_full, full).ok());
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, world, camera, 480, 480, &img_on, on).ok());
  EXPECT_EQ(renderer.crowdStats().per_level[0], 1u) << "480 px tall: level 0";
  EXPECT_EQ(img_on.pixels, img_full.pixels) << "level 0 should keep the full program";
  RenderSettings sized = on;
  sized.viewport_height = 480;
  gpu::FrameDesc f = renderer.build(world, camera, 1.0f, sized);
  f.lod_shading_level = 0;
  gpu::ImageRgba8 img_lod;
  ASSERT_TRUE(gpu->renderOffscreen(f, 480, 480, &img_lod).ok());
  EXPECT_NE(img_lod.pixels, img_full.pixels) << "the LOD program should shade this character differently";
  test::expectNoValidationMessages(*gpu);
}

// UploadOptions::lod off (`--lod off`): no chain is built, so every part has level 0 only,
// and a crowd that LOD would draw at coarser levels is drawn at level 0 with LOD on.
TEST(CrowdLod, UploadWithoutLodBuildsNoLevelsAndDrawsFullDetail) {
  OSSA_REQUIRE_GPU(gpu);
  UploadOptions upload;
  upload.lod = false;
  auto model = uploadSample(*gpu, upload);
  ASSERT_TRUE(model.ok()) << model.error().str();
  EXPECT_EQ(int((*model)->lod.levels), 1);
  ASSERT_FALSE((*model)->clips.empty());
  for (const ModelResources::Part& part : (*model)->parts) {
    EXPECT_EQ(part.lod_levels, 1);
    EXPECT_EQ(gpu->meshLevelCount(part.gpu_mesh), 1u);
  }
  World world;
  for (int i = 0; i < 64; ++i) {
    Trs place;
    place.translation = vec3(float(i % 8) * 1.5f, 0.0f, -float(i / 8) * 1.5f);
    spawnCharacter(world, *model, place, (*model)->clips.front());
  }
  updateScene(world, 0.0f);
  const Camera camera = Orbit::framing(posedBounds(world), 0.8f, 0.0f, 0.35f).camera();
  SceneRenderer renderer;
  gpu::ImageRgba8 img;
  ASSERT_TRUE(renderer.renderOffscreen(*gpu, world, camera, 160, 90, &img, RenderSettings{}).ok());
  const CrowdStats stats = renderer.crowdStats();
  EXPECT_EQ(stats.per_level[0], 64u) << "tiny characters, LOD on, and still level 0";
  test::expectNoValidationMessages(*gpu);
}

TEST(CrowdLod, GpuSkinningReadsBackInTheMeshVertexOrder) {
  OSSA_REQUIRE_GPU(gpu);
  auto model = uploadSample(*gpu);
  ASSERT_TRUE(model.ok()) << model.error().str();
  const ModelResources::Part& part = (*model)->parts.at(0);
  ASSERT_GE(part.lod_levels, 3);
  EXPECT_EQ(gpu->meshLevelCount(part.gpu_mesh), std::uint32_t(part.lod_levels));
  // A palette that moves every joint differently (up to 23 m), so a permuted read-back would show;
  // unorm16 weights allow ~1e-5 of that.
  std::vector<mat4> palette(part.mesh->skin.joints.size());
  for (std::size_t j = 0; j < palette.size(); ++j)
    palette[j] = glm::translate(mat4(1.0f), vec3(float(j), 0.5f * float(j), -float(j)));
  auto skinned = gpu->skinOnGpu(part.gpu_mesh, palette);
  if (!skinned && skinned.error().code == Errc::unsupported) GTEST_SKIP() << skinned.error().message;
  ASSERT_TRUE(skinned.ok()) << skinned.error().str();
  const std::vector<vec3> cpu = test::cpuSkin(*part.mesh, palette);
  ASSERT_EQ(skinned->size(), cpu.size());
  for (std::size_t i = 0; i < cpu.size(); ++i) ASSERT_LT(glm::length((*skinned)[i] - cpu[i]), 5e-4f) << "vertex " << i;
}

}  // namespace
}  // namespace ossa
