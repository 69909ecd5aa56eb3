// SceneRenderer::build without a GPU: the order of the draws, the merging of
// characters that share a mesh into instanced draws, the palette array the
// draws index into, the static (unskinned) path and the skeleton lines.
#include <gtest/gtest.h>

#include <memory>

#include "ossa/render/camera.hpp"
#include "ossa/render/culling.hpp"
#include "ossa/render/scene_renderer.hpp"

namespace ossa {
namespace {

/// A world built by hand: skeleton roots with a world transform, meshes that
/// follow them, palettes filled with recognisable matrices.
struct Scene {
  World world;
  std::shared_ptr<MeshData> data = std::make_shared<MeshData>();

  Entity root(vec3 at) {
    Entity e = world.create();
    Transform& t = world.add<Transform>(e);
    t.world = glm::translate(mat4(1.0f), at);
    return e;
  }
  /// A mesh with `joints` palette matrices, each a scale by (k + 1) so every entry is distinct.
  Entity mesh(Entity skeleton, std::uint32_t mesh_id, std::uint32_t texture_id, std::size_t joints,
              vec4 color = vec4(1.0f)) {
    Entity e = world.create();
    SkinnedMesh& m = world.add<SkinnedMesh>(e);
    m.mesh = MeshHandle{mesh_id};
    m.texture = TextureHandle{texture_id};
    m.base_color = color;
    m.data = data;
    m.skeleton = skeleton;
    for (std::size_t k = 0; k < joints; ++k) m.palette.push_back(glm::scale(mat4(1.0f), vec3(float(k + 1))));
    return e;
  }
};

TEST(SceneRenderer, DrawsAreSortedByMeshThenTextureAndRunsBecomeInstancedDraws) {
  Scene s;
  // Spawned out of order: mesh 2 first, then mesh 1, then more mesh 2.
  for (int i = 0; i < 2; ++i) s.mesh(s.root(vec3(float(i), 0, 0)), 2, 0, 3);
  for (int i = 0; i < 2; ++i) s.mesh(s.root(vec3(0, float(i), 0)), 1, 0, 2);
  s.mesh(s.root(vec3(0, 0, 5)), 2, 0, 3);
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, Camera{}, 1.0f);
  ASSERT_EQ(f.draws.size(), 2u);
  EXPECT_EQ(f.draws[0].mesh.id, 1u);
  EXPECT_EQ(f.draws[0].instance_count, 2u);
  EXPECT_EQ(f.draws[0].joint_count, 2u);
  EXPECT_EQ(f.draws[0].palette_offset, 0u);
  EXPECT_EQ(f.draws[1].mesh.id, 2u);
  EXPECT_EQ(f.draws[1].instance_count, 3u);
  EXPECT_EQ(f.draws[1].joint_count, 3u);
  EXPECT_EQ(f.draws[1].palette_offset, 4u);  // right after mesh 1's 2 x 2 matrices
  EXPECT_EQ(f.palettes.size(), 2u * 2u + 3u * 3u);
  EXPECT_EQ(r.drawCount(), 2u);
  EXPECT_EQ(r.paletteCount(), f.palettes.size());
  for (const gpu::DrawItem& d : f.draws) EXPECT_TRUE(d.skinned);
}

TEST(SceneRenderer, PaletteEntriesAreTheSkeletonWorldTimesTheMeshPalette) {
  Scene s;
  const vec3 at(1.5f, -2.0f, 0.25f);
  s.mesh(s.root(at), 1, 0, 4);
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, Camera{}, 1.0f);
  ASSERT_EQ(f.palettes.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const mat4 expected = glm::translate(mat4(1.0f), at) * glm::scale(mat4(1.0f), vec3(float(k + 1)));
    EXPECT_EQ(f.palettes[k], expected) << "joint " << k;
  }
}

TEST(SceneRenderer, ADifferentTextureOrColorStartsANewDraw) {
  Scene s;
  s.mesh(s.root(vec3(0)), 1, 3, 1);
  s.mesh(s.root(vec3(1)), 1, 2, 1);
  s.mesh(s.root(vec3(2)), 1, 2, 1, vec4(1, 0, 0, 1));
  s.mesh(s.root(vec3(3)), 1, 2, 1, vec4(1, 0, 0, 1));
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, Camera{}, 1.0f);
  // Sorted by texture within the mesh: texture 2 (white, red, red), then texture 3.
  ASSERT_EQ(f.draws.size(), 3u);
  EXPECT_EQ(f.draws[0].texture.id, 2u);
  EXPECT_EQ(f.draws[0].instance_count, 1u);
  EXPECT_EQ(f.draws[1].texture.id, 2u);
  EXPECT_EQ(f.draws[1].base_color, vec4(1, 0, 0, 1));
  EXPECT_EQ(f.draws[1].instance_count, 2u);
  EXPECT_EQ(f.draws[2].texture.id, 3u);
  EXPECT_EQ(f.draws[2].instance_count, 1u);
}

TEST(SceneRenderer, InstancingOffGivesOneDrawPerMesh) {
  Scene s;
  for (int i = 0; i < 5; ++i) s.mesh(s.root(vec3(float(i))), 1, 0, 2);
  RenderSettings settings;
  settings.instancing = false;
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, Camera{}, 1.0f, settings);
  ASSERT_EQ(f.draws.size(), 5u);
  for (std::size_t i = 0; i < f.draws.size(); ++i) {
    EXPECT_EQ(f.draws[i].instance_count, 1u);
    EXPECT_EQ(f.draws[i].palette_offset, 2u * i);
  }
}

TEST(SceneRenderer, SkinningOffDrawsTheBindPoseWithOneModelMatrix) {
  Scene s;
  s.data->skin.bind_shape = glm::scale(mat4(1.0f), vec3(2.0f));
  const vec3 at(0, 3, 0);
  s.mesh(s.root(at), 1, 0, 7);
  s.mesh(s.root(at), 1, 0, 7);
  RenderSettings settings;
  settings.skinning = false;
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, Camera{}, 1.0f, settings);
  ASSERT_EQ(f.draws.size(), 1u);
  EXPECT_FALSE(f.draws[0].skinned);
  EXPECT_EQ(f.draws[0].joint_count, 1u);
  EXPECT_EQ(f.draws[0].instance_count, 2u);
  ASSERT_EQ(f.palettes.size(), 2u);
  EXPECT_EQ(f.palettes[0], glm::translate(mat4(1.0f), at) * glm::scale(mat4(1.0f), vec3(2.0f)));
}

TEST(SceneRenderer, MeshesWithoutAGpuMeshOrAPaletteAreSkipped) {
  Scene s;
  s.mesh(s.root(vec3(0)), 0, 0, 2);  // no GPU mesh (a CPU-only model)
  s.mesh(s.root(vec3(0)), 1, 0, 0);  // palette not computed yet
  s.mesh(s.root(vec3(0)), 4, 0, 1);
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, Camera{}, 1.0f);
  ASSERT_EQ(f.draws.size(), 1u);
  EXPECT_EQ(f.draws[0].mesh.id, 4u);
  EXPECT_EQ(f.palettes.size(), 1u);
}

TEST(SceneRenderer, BuildReusesItsBuffersAndDescribesTheCamera) {
  Scene s;
  s.mesh(s.root(vec3(0)), 1, 0, 2);
  s.mesh(s.root(vec3(1)), 2, 0, 2);
  SceneRenderer r;
  Camera cam;
  cam.eye = vec3(0, 2, 6);
  r.build(s.world, cam, 2.0f);
  const gpu::FrameDesc& f = r.build(s.world, cam, 2.0f);  // a second build starts from empty
  EXPECT_EQ(f.draws.size(), 2u);
  EXPECT_EQ(f.palettes.size(), 4u);
  EXPECT_EQ(f.view, viewMatrix(cam));
  EXPECT_EQ(f.proj, projectionMatrix(cam, 2.0f));
  EXPECT_TRUE(f.cull_back_faces) << "single-sided materials are culled (two-sided ones per draw: Shading::double_sided)";
  EXPECT_TRUE(f.lines.empty());
}

TEST(SceneRenderer, SkeletonLinesJoinEachJointToItsParentJoint) {
  Scene s;
  auto skel = std::make_shared<SkeletonData>();
  skel->names = {"root", "node", "hip", "knee"};
  skel->parents = {-1, 0, 0, 2};
  skel->is_joint = {true, false, true, true};
  Entity root = s.root(vec3(0));
  Skeleton& k = s.world.add<Skeleton>(root);
  k.asset = skel;
  for (int i = 0; i < 4; ++i) k.model.push_back(glm::translate(mat4(1.0f), vec3(0, float(i), 0)));
  RenderSettings settings;
  settings.draw_skeleton = true;
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, Camera{}, 1.0f, settings);
  // root-hip and hip-knee; "node" is not a joint.
  ASSERT_EQ(f.lines.size(), 4u);
  EXPECT_EQ(f.lines[0].position, vec3(0, 0, 0));
  EXPECT_EQ(f.lines[1].position, vec3(0, 2, 0));
  EXPECT_EQ(f.lines[2].position, vec3(0, 2, 0));
  EXPECT_EQ(f.lines[3].position, vec3(0, 3, 0));
}

}  // namespace
}  // namespace ossa

namespace ossa {
namespace {

// Blended meshes come after every opaque one, one draw each (never instanced),
// farthest character root from the camera first: the blend pass draws them in this order.
TEST(SceneRenderer, BlendedDrawsComeLastBackToFront) {
  Scene s;
  Camera cam;
  cam.eye = {0, 0, 10};
  cam.target = {0, 0, 0};
  const float zs[4] = {2.0f, -6.0f, 5.0f, -1.0f};  // distances 8, 16, 5, 11 from the eye
  for (float z : zs) {
    Entity e = s.mesh(s.root(vec3(0, 0, z)), 3, 0, 1, vec4(1, 1, 1, 0.5f));
    s.world.get<SkinnedMesh>(e).shading.alpha_mode = AlphaMode::blend;
  }
  for (int i = 0; i < 2; ++i) s.mesh(s.root(vec3(float(i), 0, 0)), 3, 0, 1);  // opaque, same mesh: instanced
  Entity cut = s.mesh(s.root(vec3(0, 0, 9)), 4, 0, 1);
  s.world.get<SkinnedMesh>(cut).shading.alpha_mode = AlphaMode::mask;  // cutout: drawn with the opaque ones
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(s.world, cam, 1.0f);
  ASSERT_EQ(f.draws.size(), 2u + 4u);
  EXPECT_EQ(f.draws[0].shading.alpha_mode, AlphaMode::opaque);
  EXPECT_EQ(f.draws[0].instance_count, 2u);
  EXPECT_EQ(f.draws[1].shading.alpha_mode, AlphaMode::mask);
  const float want_z[4] = {-6.0f, -1.0f, 2.0f, 5.0f};  // back to front
  for (std::size_t i = 0; i < 4; ++i) {
    const gpu::DrawItem& d = f.draws[2 + i];
    EXPECT_EQ(d.shading.alpha_mode, AlphaMode::blend);
    EXPECT_EQ(d.instance_count, 1u);
    EXPECT_FLOAT_EQ(f.palettes[d.palette_offset][3].z, want_z[i]) << "blended draw " << i;
  }
  // Seen from the other side the order flips.
  cam.eye = {0, 0, -10};
  const gpu::FrameDesc& g = r.build(s.world, cam, 1.0f);
  EXPECT_FLOAT_EQ(g.palettes[g.draws[2].palette_offset][3].z, 5.0f);
  EXPECT_FLOAT_EQ(g.palettes[g.draws[5].palette_offset][3].z, -6.0f);
}

/// A character root with a one-node skeleton at `at` and culling/LOD figures.
Entity lodRoot(World& world, vec3 at, std::array<float, kMaxLodLevels> errors, std::uint8_t levels) {
  Entity e = world.create();
  Transform& t = world.add<Transform>(e);
  t.world = glm::translate(mat4(1.0f), at);
  Skeleton& s = world.add<Skeleton>(e);
  s.model = {mat4(1.0f), glm::translate(mat4(1.0f), vec3(0, 1.8f, 0))};  // feet and head
  CharacterLod& lod = world.add<CharacterLod>(e);
  lod.skin_margin = 0.3f;
  lod.error = errors;
  lod.levels = levels;
  return e;
}

Entity lodMesh(World& world, Entity root, std::uint32_t mesh_id) {
  Entity e = world.create();
  SkinnedMesh& m = world.add<SkinnedMesh>(e);
  m.mesh = MeshHandle{mesh_id};
  m.data = std::make_shared<MeshData>();
  m.skeleton = root;
  m.palette.assign(2, mat4(1.0f));
  return e;
}

Camera lookingDownMinusZ() {
  Camera c;
  c.eye = vec3(0, 1, 5);
  c.target = vec3(0, 1, 0);
  c.far_z = 500.0f;
  return c;
}

TEST(SceneRendererCulling, CharactersOutsideTheViewDropOutOfTheInstancedDraw) {
  World w;
  for (float x : {-1.0f, 0.0f, 1.0f}) lodMesh(w, lodRoot(w, vec3(x, 0, 0), {}, 1), 7);
  lodMesh(w, lodRoot(w, vec3(0, 0, 20), {}, 1), 7);    // behind the camera
  lodMesh(w, lodRoot(w, vec3(80, 0, 0), {}, 1), 7);    // far to the right
  SceneRenderer r;
  const gpu::FrameDesc& f = r.build(w, lookingDownMinusZ(), 16.0f / 9.0f);
  ASSERT_EQ(f.draws.size(), 1u);
  EXPECT_EQ(f.draws[0].instance_count, 3u);
  EXPECT_EQ(f.palettes.size(), 3u * 2u) << "culled characters write no palette";
  EXPECT_EQ(r.crowdStats().characters, 5u);
  EXPECT_EQ(r.crowdStats().culled, 2u);
  EXPECT_EQ(r.crowdStats().per_level[0], 3u);
  RenderSettings all;
  all.culling = false;
  EXPECT_EQ(r.build(w, lookingDownMinusZ(), 16.0f / 9.0f, all).draws[0].instance_count, 5u);
}

TEST(SceneRendererCulling, TheMarginKeepsACharacterWhoseSkinReachesIntoTheView) {
  World w;
  // Joints just outside the left edge of the view (half-width at z = 0 is 5 x tan(0.4) x 16/9 ~ 3.8).
  Entity root = lodRoot(w, vec3(-4.1f, 0, 0), {}, 1);
  lodMesh(w, root, 7);
  SceneRenderer r;
  EXPECT_EQ(r.build(w, lookingDownMinusZ(), 16.0f / 9.0f).draws.size(), 1u);
  w.get<CharacterLod>(root).skin_margin = 0.0f;
  w.get<Transform>(root).world = glm::translate(mat4(1.0f), vec3(-6.0f, 0, 0));
  EXPECT_EQ(r.build(w, lookingDownMinusZ(), 16.0f / 9.0f).draws.size(), 0u);
}

TEST(SceneRendererCulling, FarCharactersGetCoarserLevelsAndSeparateDraws) {
  World w;
  const std::array<float, kMaxLodLevels> errors{0.0f, 0.01f, 0.1f};
  lodMesh(w, lodRoot(w, vec3(0, 0, 0), errors, 3), 7);      // 5 m away
  lodMesh(w, lodRoot(w, vec3(0, 0, -200), errors, 3), 7);   // 205 m away
  lodMesh(w, lodRoot(w, vec3(1, 0, -200), errors, 3), 7);
  SceneRenderer r;
  RenderSettings s;
  s.viewport_height = 720;
  const gpu::FrameDesc& f = r.build(w, lookingDownMinusZ(), 16.0f / 9.0f, s);
  // 720 / 2 / tan(0.4) = 853 px per metre at 1 m: 0.01 m is 1.7 px at 5 m, 0.1 m is 0.42 px at 205 m.
  ASSERT_EQ(f.draws.size(), 2u);
  EXPECT_EQ(f.draws[0].lod, 0u);
  EXPECT_EQ(f.draws[0].instance_count, 1u);
  EXPECT_EQ(f.draws[1].lod, 2u);
  EXPECT_EQ(f.draws[1].instance_count, 2u);
  EXPECT_EQ(r.crowdStats().per_level[0], 1u);
  EXPECT_EQ(r.crowdStats().per_level[2], 2u);
  s.lod = false;
  const gpu::FrameDesc& full = r.build(w, lookingDownMinusZ(), 16.0f / 9.0f, s);
  ASSERT_EQ(full.draws.size(), 1u);
  EXPECT_EQ(full.draws[0].lod, 0u);
}

TEST(SceneRendererCulling, TheColorPassNeverDrawsAWeldedLevelTheShadowPassMay) {
  World w;
  // Levels 2 and 3 weld UV seams (colour_levels = 2): depth only.
  const std::array<float, kMaxLodLevels> errors{0.0f, 0.01f, 0.02f, 0.05f};
  for (vec3 at : {vec3(0.0f), vec3(0, 0, -200)}) {
    Entity root = lodRoot(w, at, errors, 4);
    w.get<CharacterLod>(root).color_levels = 2;
    lodMesh(w, root, 7);
  }
  SceneRenderer r;
  RenderSettings s;
  s.shadows = true;
  const gpu::FrameDesc& f = r.build(w, lookingDownMinusZ(), 16.0f / 9.0f, s);
  // Camera: 0.01 m is 1.7 px at 5 m (level 0); at 205 m level 3 would be 0.2 px, but level 1
  // is the coarsest the colour pass may draw. Shadow map: the light's box spans both (about
  // 0.3 m a texel), so every level is within 1.2 texels and both cast with level 3.
  ASSERT_EQ(f.draws.size(), 2u);
  EXPECT_EQ(f.draws[0].lod, 0u);
  EXPECT_EQ(f.draws[1].lod, 1u);
  for (const gpu::DrawItem& d : f.draws) EXPECT_EQ(d.shadow_lod, 3u);
  EXPECT_EQ(r.crowdStats().per_level[1], 1u);
  EXPECT_EQ(r.crowdStats().shadow_per_level[3], 2u);
  s.shadows = false;
  for (const gpu::DrawItem& d : r.build(w, lookingDownMinusZ(), 16.0f / 9.0f, s).draws) EXPECT_LT(d.lod, 2u);
}

TEST(SceneRendererCulling, TheLevelHoldsInsideTheHysteresisBand) {
  World w;
  const std::array<float, kMaxLodLevels> errors{0.0f, 0.01f};
  Entity root = lodRoot(w, vec3(0), errors, 2);
  lodMesh(w, root, 7);
  SceneRenderer r;
  RenderSettings s;
  s.lod_pixel_error = 1.0f;
  s.lod_hysteresis = 0.25f;
  // Level 1 is 1 px at distance d = 8.53 / px: coarser below 0.75 px, finer above 1.25 px.
  auto at = [&](float px) {
    const float depth = 853.3f * 0.01f / px;
    w.get<Transform>(root).world = glm::translate(mat4(1.0f), vec3(0, 0, 5.0f - depth + 0.0f));
    const gpu::FrameDesc& f = r.build(w, lookingDownMinusZ(), 16.0f / 9.0f, s);
    return f.draws.empty() ? -1 : int(f.draws[0].lod);
  };
  EXPECT_EQ(at(2.0f), 0);
  EXPECT_EQ(at(0.9f), 0) << "not yet coarser: within the band";
  EXPECT_EQ(at(0.6f), 1);
  EXPECT_EQ(at(1.1f), 1) << "kept: within the band";
  EXPECT_EQ(at(1.4f), 0);
}

TEST(SceneRendererCulling, WithShadowsACharacterOutsideTheViewStillCastsIntoTheMap) {
  World w;
  for (float x : {-3.0f, 0.0f, 3.0f}) lodMesh(w, lodRoot(w, vec3(x, 0, 0), {}, 1), 7);  // the receivers
  lodMesh(w, lodRoot(w, vec3(0, 0, 9), {}, 1), 7);     // behind the camera, inside the light's box
  lodMesh(w, lodRoot(w, vec3(300, 0, 0), {}, 1), 7);   // far away: neither
  SceneRenderer r;
  RenderSettings s;
  s.shadows = true;
  s.light_dir = vec3(0, -1, -0.2f);
  const gpu::FrameDesc& f = r.build(w, lookingDownMinusZ(), 16.0f / 9.0f, s);
  ASSERT_EQ(f.draws.size(), 2u);
  EXPECT_EQ(f.draws[0].visibility, gpu::kVisibleShadow);
  EXPECT_EQ(f.draws[1].visibility, gpu::kVisibleAll);
  EXPECT_EQ(f.draws[1].instance_count, 3u);
  EXPECT_EQ(r.crowdStats().shadow_only, 1u);
  EXPECT_EQ(r.crowdStats().culled, 1u);
}

TEST(Culling, SpheresAgainstAVulkanClipSpace) {
  const Camera c = lookingDownMinusZ();
  const Frustum f = Frustum::fromViewProj(projectionMatrix(c, 1.0f) * viewMatrix(c));
  EXPECT_TRUE(f.intersects({vec3(0, 1, 0), 0.1f}));
  EXPECT_FALSE(f.intersects({vec3(0, 1, 6), 0.5f}));     // behind the eye
  EXPECT_TRUE(f.intersects({vec3(0, 1, 5.2f), 0.5f}));   // around the eye
  EXPECT_FALSE(f.intersects({vec3(0, 1, -600), 1.0f}));  // past the far plane
  EXPECT_FALSE(f.intersects({vec3(0, 10, 0), 1.0f}));    // above (tan(0.4) x 5 = 2.1)
  EXPECT_TRUE(f.intersects({vec3(0, 3.5f, 0), 1.5f}));   // reaching in from above
  EXPECT_FLOAT_EQ(maxScale(glm::scale(mat4(1.0f), vec3(1, 3, 2))), 3.0f);
}

}  // namespace
}  // namespace ossa
