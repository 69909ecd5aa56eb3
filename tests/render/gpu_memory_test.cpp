// GPU memory and uploads (engine/src/gpu/memory_pool.hpp, staging_ring.hpp):
// a model of 20 meshes and 10 textures takes a handful of vkAllocateMemory
// calls, not one per buffer and image; its uploads are batched and submitted
// with the first frame, which draws every mesh with its texture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "support/gpu_fixture.hpp"

namespace ossa {
namespace {

constexpr int kMeshes = 20, kTextures = 10, kColumns = 5, kRows = 4;
constexpr int kSize = 200;  // pixels of the frame, each side

/// Cell `i` of a kColumns x kRows grid over clip space, as a grid of n x n vertices
/// (a realistic vertex count, not one quad).
MeshData cellMesh(int i, int n) {
  MeshData m;
  m.name = "cell" + std::to_string(i);
  const float w = 1.8f / kColumns, h = 1.8f / kRows;
  const float x0 = -0.9f + float(i % kColumns) * w, y0 = -0.9f + float(i / kColumns) * h;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float u = float(x) / float(n - 1), v = float(y) / float(n - 1);
      m.positions.push_back({x0 + 0.1f * w + u * 0.8f * w, y0 + 0.1f * h + v * 0.8f * h, 0.5f});
      m.normals.push_back({0, 0, -1});
      m.uvs.push_back({u, v});
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const auto a = std::uint32_t(y * n + x), b = a + 1, c = a + std::uint32_t(n), d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  return m;
}

/// Texture `i`: one colour of its own (sRGB bytes), `side` texels square.
ImageData cellTexture(int i, int side) {
  ImageData img;
  img.name = "tex" + std::to_string(i);
  img.found = true;
  img.width = img.height = side;
  const std::uint8_t c[4] = {std::uint8_t(20 + 23 * i), std::uint8_t(230 - 19 * i), std::uint8_t(60 + 17 * i), 255};
  img.rgba.resize(std::size_t(side) * side * 4);
  for (std::size_t p = 0; p < img.rgba.size(); p += 4)
    for (int k = 0; k < 4; ++k) img.rgba[p + k] = c[k];
  return img;
}

/// The pixel at the centre of cell `i` of a kSize x kSize frame.
const std::uint8_t* cellCentre(const gpu::ImageRgba8& img, int i) {
  const float cx = -0.9f + (float(i % kColumns) + 0.5f) * 1.8f / kColumns;
  const float cy = -0.9f + (float(i / kColumns) + 0.5f) * 1.8f / kRows;
  return img.at(int((cx + 1.0f) * 0.5f * kSize), int((cy + 1.0f) * 0.5f * kSize));
}

/// Unlit draws of every mesh, textures on the first kTextures, with the identity as model matrix.
std::vector<gpu::DrawItem> cellDraws(const std::vector<MeshHandle>& meshes, const std::vector<TextureHandle>& textures) {
  std::vector<gpu::DrawItem> draws;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    gpu::DrawItem d;
    d.mesh = meshes[i];
    d.skinned = false;
    d.shading.unlit = true;
    if (i < textures.size()) d.texture = textures[i];
    else d.base_color = vec4(0.5f, 0.5f, 0.5f, 1.0f);
    draws.push_back(d);
  }
  return draws;
}

TEST(GpuMemory, TwentyMeshesAndTenTexturesTakeAHandfulOfAllocationsAndDrawInTheFirstFrame) {
  OSSA_REQUIRE_GPU(gpu);
  const mat4 identity(1.0f);
  gpu::FrameDesc f;
  f.cull_back_faces = false;
  f.palettes = std::span<const mat4>(&identity, 1);
  ASSERT_TRUE(gpu->renderOffscreen(f, kSize, kSize, nullptr).ok());  // the target exists before counting
  const gpu::GpuCounters before = gpu->counters();

  std::vector<MeshHandle> meshes;
  for (int i = 0; i < kMeshes; ++i) {
    auto m = gpu->createMesh(cellMesh(i, 48));
    ASSERT_TRUE(m) << m.error().str();
    meshes.push_back(*m);
  }
  std::vector<TextureHandle> textures;
  for (int i = 0; i < kTextures; ++i) {  // 10 x 4 MiB of texels: more than the 16 MiB staging ring holds
    auto t = gpu->createTexture(cellTexture(i, 1024));
    ASSERT_TRUE(t) << t.error().str();
    textures.push_back(*t);
  }
  const gpu::GpuCounters created = gpu->counters();
  std::printf("[ memory ] %d meshes + %d textures: %llu vkAllocateMemory, %llu buffers, %llu upload batches\n", kMeshes,
              kTextures, static_cast<unsigned long long>(created.device_allocations - before.device_allocations),
              static_cast<unsigned long long>(created.buffer_creations - before.buffer_creations),
              static_cast<unsigned long long>(created.upload_batches - before.upload_batches));
  EXPECT_GE(created.buffer_creations - before.buffer_creations, std::uint64_t(2 * kMeshes)) << "vertex + index each";
  EXPECT_LE(created.device_allocations - before.device_allocations, 5u) << "sub-allocated from a few blocks";
  EXPECT_LT(created.upload_batches - before.upload_batches, 6u) << "batched, not one submit per resource";

  const std::vector<gpu::DrawItem> draws = cellDraws(meshes, textures);
  f.draws = draws;
  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(f, kSize, kSize, &img).ok());
  for (int i = 0; i < kMeshes; ++i) {
    const std::uint8_t* px = cellCentre(img, i);
    const ImageData expected = i < kTextures ? cellTexture(i, 1) : ImageData{};
    const std::uint8_t grey = std::uint8_t(std::lround(test::toSrgb(0.5f) * 255.0f));
    for (int k = 0; k < 3; ++k) {
      const int want = i < kTextures ? expected.rgba[std::size_t(k)] : grey;
      EXPECT_NEAR(px[k], want, 3) << "cell " << i << " channel " << k;
    }
  }
  if (HasFailure()) test::dump(img, "gpu_memory_cells");
  test::expectNoValidationMessages(*gpu);
}

TEST(GpuMemory, MeshesMadeBetweenFramesUploadInOneBatchAndReleasedOnesFreeTheirRanges) {
  OSSA_REQUIRE_GPU(gpu);
  const mat4 identity(1.0f);
  gpu::FrameDesc f;
  f.cull_back_faces = false;
  f.palettes = std::span<const mat4>(&identity, 1);
  ASSERT_TRUE(gpu->renderOffscreen(f, kSize, kSize, nullptr).ok());
  const gpu::GpuCounters before = gpu->counters();
  std::vector<MeshHandle> meshes;
  for (int i = 0; i < kMeshes; ++i) meshes.push_back(*gpu->createMesh(cellMesh(i, 16)));
  EXPECT_EQ(gpu->counters().upload_batches, before.upload_batches) << "nothing submitted before the frame";
  std::vector<gpu::DrawItem> draws = cellDraws(meshes, {});
  f.draws = draws;
  gpu::ImageRgba8 img;
  ASSERT_TRUE(gpu->renderOffscreen(f, kSize, kSize, &img).ok());
  EXPECT_EQ(gpu->counters().upload_batches, before.upload_batches + 1) << "one batch for twenty meshes";
  EXPECT_GT(cellCentre(img, kMeshes - 1)[0], 100) << "the last mesh drew";

  // Released and made again: the ranges come back, no new memory.
  const gpu::GpuCounters loaded = gpu->counters();
  for (int round = 0; round < 3; ++round) {
    for (MeshHandle m : meshes) gpu->destroyMesh(m);
    meshes.clear();
    for (int i = 0; i < kMeshes; ++i) meshes.push_back(*gpu->createMesh(cellMesh(i, 16)));
  }
  EXPECT_EQ(gpu->counters().device_allocations, loaded.device_allocations);
  EXPECT_EQ(gpu->counters().device_memory_bytes, loaded.device_memory_bytes);
  auto doomed = gpu->createMesh(cellMesh(0, 16));  // made and dropped before any frame copied it
  ASSERT_TRUE(doomed);
  gpu->destroyMesh(*doomed);
  draws = cellDraws(meshes, {});
  f.draws = draws;
  const Status st = gpu->renderOffscreen(f, kSize, kSize, &img);
  ASSERT_TRUE(st.ok()) << st.error().str();
  EXPECT_GT(cellCentre(img, 0)[0], 100) << "the remade meshes drew";
  test::expectNoValidationMessages(*gpu);
}

}  // namespace
}  // namespace ossa
