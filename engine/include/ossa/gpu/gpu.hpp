#pragma once
// ossa::gpu::Gpu — the device and everything drawn with it. The only public
// face of the Vulkan layer: no Vulkan type appears here (pimpl), engine code
// passes typed handles and plain frame descriptions.
//
// Ownership: Gpu owns every mesh, texture, target and pipeline it creates;
// a mesh or texture handle stays valid until destroyMesh/destroyTexture (or a
// GpuResources holding it goes) or the Gpu is destroyed. Not thread-safe: call
// from one thread. Inside (engine/src/gpu, docs/architecture.md): a Device,
// resource tables, a pipeline cache, an offscreen and a window target, and one
// frame recorder that records the same pass list into either target. After a failed call the Gpu is still usable unless the error is
// Errc::device_lost.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ossa/assets/model_asset.hpp"
#include "ossa/core/math.hpp"
#include "ossa/core/result.hpp"
#include "ossa/core/handles.hpp"
#include "ossa/gpu/gpu_types.hpp"

struct GLFWwindow;

namespace ossa::gpu {

/// How to create the Gpu. Defaults suit headless rendering and tests.
struct GpuOptions {
  bool validation = true;           ///< enable VK_LAYER_KHRONOS_validation when installed
  bool require_validation = false;  ///< fail if the layer is missing (tests set it)
  std::string device;               ///< substring of the device name; empty: discrete > integrated > virtual > cpu (the ossa program passes $OSSA_DEVICE)
  GLFWwindow* window = nullptr;     ///< when set: surface + swapchain support for this window
  bool vsync = true;                ///< window present mode FIFO (else MAILBOX/IMMEDIATE when available)
  std::string app_name = "ossa";    ///< for the instance and debug names
  int msaa = 4;                     ///< samples per pixel (1, 2, 4, 8), clamped to what the device supports;
                                    ///< 0: the device's default, defaultMsaa(): 4, or 1 on a CPU device
  bool eager_pipelines = false;     ///< build the common pipelines (every skinning method, shadows on and off, ...)
                                    ///< with each render pass, not each on the first frame that draws with it (the
                                    ///< viewer sets it: switching a method or look live then never stalls a frame)
};

/// What the validation layer said since creation (or the last reset).
struct ValidationStats {
  std::uint32_t errors = 0;
  std::uint32_t warnings = 0;
  std::vector<std::string> messages;  ///< the first 32 messages of warning severity or above
};

/// How a skinned draw's palette entries are laid out, and so which skinned.vert
/// variant (specialization constant SKINNING) reads them. docs/rendering.md.
enum class PaletteLayout : std::uint8_t {
  matrices,                 ///< linear blend skinning: one mat4 per joint
  dual_quaternions,         ///< two joints per mat4: columns real, dual of joint 2k, then of joint 2k + 1
  dual_quaternions_scaled,  ///< two mat4 per joint: the scale/shear matrix, then (real, dual, unused, unused)
};

/// DrawItem::visibility bits: which passes draw the item.
inline constexpr std::uint8_t kVisibleCamera = 1;  ///< the scene pass (the camera sees it)
inline constexpr std::uint8_t kVisibleShadow = 2;  ///< the shadow pass (it casts into the key light's map)
inline constexpr std::uint8_t kVisibleAll = kVisibleCamera | kVisibleShadow;

/// A range of a mesh's index buffer: one level of detail.
struct IndexRange {
  std::uint32_t first = 0;  ///< first index
  std::uint32_t count = 0;  ///< indices (3 per triangle)
};

/// A mesh's levels of detail and vertex order on the GPU (ossa/render/mesh_lod.hpp makes them).
struct MeshLevels {
  std::vector<std::uint32_t> indices;       ///< every level's triangle list, one after the other, in the GPU vertex numbering
  std::vector<IndexRange> levels;           ///< into `indices`; level 0 (full detail) first, then coarser
  std::vector<std::uint32_t> vertex_order;  ///< GPU vertex i is MeshData vertex vertex_order[i] (a permutation); empty: the same
};

/// The key light's shadow map: kShadowMapSize texels square.
inline constexpr std::uint32_t kShadowMapSize = 1024;

/// One draw: a mesh with its palette slice, possibly instanced.
struct DrawItem {
  MeshHandle mesh{};
  TextureHandle texture{};          ///< none: base colour only
  vec4 base_color{1.0f};
  std::uint32_t palette_offset = 0; ///< first mat4 of instance 0 in FrameDesc::palettes
  std::uint32_t joint_count = 1;    ///< palette stride per instance
  std::uint32_t instance_count = 1;
  bool skinned = true;              ///< false: the static pipeline (palette[offset] is the model matrix)
  Shading shading{};                ///< specular, emission, alpha mode (blend: drawn by the blend pass, in order)
  PaletteLayout palette_layout = PaletteLayout::matrices;  ///< skinned: how the palette slice is laid out
  std::uint32_t morph_offset = 0;   ///< first weight of instance 0 in FrameDesc::morph_weights
  std::uint32_t morph_stride = 0;   ///< morph weights per instance (the model's channels); 0 = not morphed
  std::uint8_t lod = 0;             ///< level of detail (MeshLevels); past the mesh's last level: its last
  std::uint8_t shadow_lod = 0;      ///< the level the shadow pass draws (depth only: may be a level with UV seams welded)
  std::uint8_t visibility = kVisibleAll;  ///< the passes that draw it (kVisibleCamera, kVisibleShadow)
  TextureHandle emission_texture{};  ///< none: Shading::emission alone; else emission x this texture (sRGB)
  MaterialMaps maps{};               ///< metallic-roughness, normal and occlusion textures; every slot's coordinates
};

/// The vertices createMesh uploads for `mesh`: each row of kVertexAttributes (gpu_types.hpp) from
/// the mesh's array, or its default where the mesh has none (normal +Y, uv and uv1 0, colour white
/// or `colors`, joint 0 weight 1, tangent (1, 0, 0, 1)).
std::vector<Vertex> interleaveVertices(const MeshData& mesh, std::span<const vec4> colors = {});

/// How a texture's texels are read (Gpu::createTexture).
enum class TextureEncoding : std::uint8_t {
  srgb,    ///< colour: the sampler decodes sRGB to linear
  linear,  ///< data (metallic-roughness, normal, occlusion): read as stored
};

/// A coloured world-space line segment (skeleton overlay), drawn without depth test.
struct LineVertex {
  vec3 position;
  vec4 color;
};

/// Tone mapping of the lit colour (after exposure), before the sRGB encoding. docs/rendering.md.
enum class Tonemap : std::uint8_t {
  none,     ///< linear colour clamped by the target
  neutral,  ///< Khronos PBR Neutral (the default of `ossa view` and `render`)
  aces,     ///< ACES filmic (Narkowicz's fit)
};

/// A linear RGBA float image, row 0 at the top.
struct FloatImage {
  int width = 0, height = 0;
  std::vector<float> rgba;  ///< width x height x 4
};

/// The environment's light as the shaders read it: ossa/render/environment.hpp makes it
/// from a studio description or an .hdr/.exr file. Gpu::setEnvironment checks and uploads it.
struct EnvironmentMaps {
  /// Equirectangular radiance (u: azimuth atan2(z, x), v: polar angle from +Y), 2:1; level i
  /// is prefiltered with GGX for perceptual roughness i / (levels - 1), each level half the last
  /// (at least 1 x 1). Level 0 is also the background.
  std::vector<FloatImage> specular;
  /// SH9 (bands 0-2, order 00, 1-1, 10, 11, 2-2, 2-1, 20, 21, 22) of the irradiance / pi.
  std::array<vec3, kShCoefficients> irradiance_sh{};
  /// The split-sum DFG table: texel (n.v, roughness), texel centres at (i + 0.5) / size;
  /// r = integral of Fc G_vis (Fc = (1 - v.h)^5), g = integral of G_vis (F = 1), b and a unused.
  FloatImage dfg;
};

/// FrameDesc::lod_shading_level: no draw uses the shading level of detail.
inline constexpr std::uint8_t kNoLodShading = 255;

/// Everything one frame draws. Spans are read during the call only.
struct FrameDesc {
  mat4 view{1.0f};
  mat4 proj{1.0f};                           ///< Vulkan clip space (y down, z in [0,1])
  vec3 light_dir{-0.4f, -0.8f, -0.45f};      ///< direction the light travels
  vec3 light_color{3.0f};                    ///< the key light's illuminance (linear; a white Lambert surface facing it: 3/pi)
  float environment_intensity = 0.0f;        ///< scale of the environment's light (Gpu::setEnvironment); 0: none
  bool environment_background = false;      ///< the background shows the environment (else clear_color)
  float exposure = 0.0f;                     ///< EV: the lit colour is scaled by 2^exposure before tone mapping
  Tonemap tonemap = Tonemap::none;
  vec4 clear_color{0.0070f, 0.0080f, 0.0116f, 1.0f};  ///< linear (every colour here is; the target is sRGB)
  bool cull_back_faces = true;
  /// The scene pass draws the opaque and cutout items of this level of detail (DrawItem::lod) or
  /// coarser with the shading level of detail: lit.frag without the metallic-roughness, normal and
  /// occlusion textures, its environment light from SH9 (docs/rendering.md). kNoLodShading: none.
  std::uint8_t lod_shading_level = kNoLodShading;
  std::span<const mat4> palettes;            ///< every palette of the frame (world space)
  std::span<const DrawItem> draws;
  std::span<const LineVertex> lines;         ///< pairs of vertices
  std::span<const float> morph_weights;      ///< every morphed instance's weights (DrawItem::morph_offset)
  bool shadows = false;                      ///< the key light casts shadows (shadow pass, PCF) on meshes and ground
  mat4 shadow_view_proj{1.0f};               ///< the key light's clip space (Vulkan), covering casters and receivers
  vec4 ground{0.0f};                         ///< ground square: xyz = centre (world), w = half its side; w = 0: no ground
  vec4 ground_color{0.26f, 0.27f, 0.29f, 1.0f};  ///< linear
  vec3 ground_normal{0.0f, 1.0f, 0.0f};      ///< unit normal of the ground plane (tilted: --ground-tilt)
};

/// A CPU copy of a rendered image: RGBA8, row 0 at the top.
struct ImageRgba8 {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t* at(int x, int y) { return &pixels[(static_cast<std::size_t>(y) * width + x) * 4]; }
  const std::uint8_t* at(int x, int y) const { return &pixels[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

/// Counters for the allocation test and the benchmarks.
struct GpuCounters {
  std::uint64_t device_allocations = 0;   ///< vkAllocateMemory calls so far (memory blocks and dedicated allocations)
  std::uint64_t upload_batches = 0;       ///< upload batches submitted so far (each with its fence)
  std::uint64_t buffer_creations = 0;     ///< vkCreateBuffer calls so far
  std::uint64_t palette_bytes_uploaded = 0;
  std::uint32_t palette_capacity = 0;     ///< mat4s per frame-in-flight buffer
  std::uint64_t device_memory_bytes = 0;  ///< device memory allocated now (bytes of every block and dedicated allocation)
  std::uint32_t meshes = 0;               ///< meshes alive now
  std::uint32_t textures = 0;             ///< textures alive now (the built-in 1x1 defaults not counted)
};

class Gpu {
 public:
  /// Creates instance, device and pipelines. Errors: no Vulkan device
  /// (Errc::not_found), no device matching `device`, missing required layer.
  static Result<std::unique_ptr<Gpu>> create(const GpuOptions& options = {});
  ~Gpu();
  Gpu(const Gpu&) = delete;
  Gpu& operator=(const Gpu&) = delete;

  /// True when a Vulkan loader and at least one physical device exist (for tests to skip).
  static bool available();

  std::string deviceName() const;
  /// The device is a CPU implementation (VK_PHYSICAL_DEVICE_TYPE_CPU: lavapipe, SwiftShader).
  bool cpuDevice() const;
  /// What GpuOptions::msaa = 0 picks: 4 samples per pixel, or 1 on a CPU device, where every
  /// sample costs rasterizer time on the same cores that run the program (docs/rendering.md).
  int defaultMsaa() const;
  ValidationStats validationStats() const;
  GpuCounters counters() const;

  /// Uploads a mesh in the Vertex format (gpu_types.hpp). A mesh without
  /// joints/weights gets joint 0 weight 1. Colours: `colors` (may be empty: white).
  /// `levels` (may be null: one level, the mesh's indices in its vertex order) gives the
  /// levels of detail and the vertex order; it is checked (a permutation, indices in range).
  Result<MeshHandle> createMesh(const MeshData& mesh, std::span<const vec4> colors = {},
                                const MeshLevels* levels = nullptr);
  /// Levels of detail of a mesh (0 for an invalid handle).
  std::uint32_t meshLevelCount(MeshHandle mesh) const;
  /// Vertex and index counts of a mesh.
  std::uint32_t meshVertexCount(MeshHandle mesh) const;
  /// Replaces the environment's maps (waits for the frames in flight). Until the first call: a black
  /// environment and a DFG table of (0, 1) (no multiple-scattering compensation). Errors: levels
  /// that are empty, not 2:1 halving, larger than 4096 x 2048 or with non-finite texels; a DFG table
  /// that is empty or not square (Errc::invalid_argument).
  Status setEnvironment(const EnvironmentMaps& maps);
  /// Uploads RGBA8 pixels as a sampled texture (a full mip chain made with blits where the
  /// format allows it, trilinear filtering, repeat): sRGB-encoded colour (VK_FORMAT_R8G8B8A8_SRGB,
  /// base colour and emission) or linear data (VK_FORMAT_R8G8B8A8_UNORM: metallic-roughness,
  /// normal and occlusion maps).
  Result<TextureHandle> createTexture(const ImageData& image, TextureEncoding encoding = TextureEncoding::srgb);
  /// Releases a mesh or texture and its device memory (waits until no frame in
  /// flight uses it). The handle, and every copy of it, becomes invalid: a
  /// frame that draws it fails with Errc::invalid_argument. Unknown or already
  /// released handles are ignored.
  void destroyMesh(MeshHandle mesh);
  void destroyTexture(TextureHandle texture);

  /// Samples per pixel of the offscreen frames from now on: `samples` (1, 2, 4, 8) clamped
  /// to what the device supports (the highest supported count not above it); returns the count
  /// used. The window keeps GpuOptions::msaa. Read-back always gets the resolved image.
  int setMsaa(int samples);
  /// Samples per pixel of the offscreen frames.
  int msaa() const;
  /// The highest sample count the device supports for colour + depth targets (at most 8).
  int maxMsaa() const;

  /// Renders one frame offscreen at width x height (the target is created on
  /// first use and recreated when the size changes) and, if `out` is given,
  /// reads the colour image back.
  Status renderOffscreen(const FrameDesc& frame, int width, int height, ImageRgba8* out);

  /// Runs skinned.vert (the real SPIR-V, WRITE_BACK on) over every vertex of
  /// `mesh` with `palette` (laid out as `layout` says, one instance), returning
  /// the skinned positions in vertex order. `morph_weights` (one per morph
  /// channel, may be empty) morph the mesh first.
  Result<std::vector<vec3>> skinOnGpu(MeshHandle mesh, std::span<const mat4> palette,
                                      PaletteLayout layout = PaletteLayout::matrices,
                                      std::span<const float> morph_weights = {});

  // --- Window (only with GpuOptions::window) ---
  /// Renders and presents one frame; recreates the swapchain when the window
  /// was resized; returns ok and draws nothing while minimized. `draw_imgui`
  /// draws this frame's Dear ImGui data (ImGui::Render() already called).
  Status renderToWindow(const FrameDesc& frame, bool draw_imgui);
  /// Reads back the last presented window frame (for screenshots).
  Result<ImageRgba8> lastWindowFrame();
  /// Initializes the Dear ImGui Vulkan backend for the window (ImGui context must exist).
  Status initImGui();
  void shutdownImGui();
  /// Starts a Dear ImGui frame in the Vulkan backend (ImGui_ImplVulkan_NewFrame); no-op before initImGui().
  void imguiNewFrame();
  /// Waits until the device is idle.
  void waitIdle();

  struct Impl;  ///< opaque; defined in engine/src/gpu

 private:
  friend class GpuResources;
  friend struct GpuAccess;  ///< the test hooks (gpu_testing.hpp)
  Gpu();
  std::unique_ptr<Impl> impl_;
};

/// RAII owner of meshes and textures of one Gpu (a model's resources):
/// releases them when it goes. If the Gpu went first, there is nothing left
/// to release and it does nothing. Move-only.
class GpuResources {
 public:
  GpuResources() = default;
  explicit GpuResources(Gpu& gpu);
  GpuResources(GpuResources&& o) noexcept = default;
  GpuResources& operator=(GpuResources&& o) noexcept;
  GpuResources(const GpuResources&) = delete;
  GpuResources& operator=(const GpuResources&) = delete;
  ~GpuResources() { release(); }

  /// Takes ownership of a handle created on this Gpu.
  void own(MeshHandle mesh) { meshes_.push_back(mesh); }
  void own(TextureHandle texture) { textures_.push_back(texture); }
  /// Releases every owned handle now (waits for the frames in flight once).
  void release();

 private:
  std::weak_ptr<Gpu*> gpu_;  ///< expires with the Gpu
  std::vector<MeshHandle> meshes_;
  std::vector<TextureHandle> textures_;
};

}  // namespace ossa::gpu
