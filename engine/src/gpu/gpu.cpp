// Gpu: the public face over the parts (device, tables, targets, recorder).
#include "ossa/gpu/gpu.hpp"

#include <algorithm>
#include <cstring>

#include "gpu/gpu_impl.hpp"
#include "gpu/staging_ring.hpp"

namespace ossa::gpu {

namespace {
bool isCpu(const Device& d) { return d.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU; }
/// GpuOptions::msaa = 0: every sample costs rasterizer time on a CPU device's own cores.
int defaultSamples(const Device& d) { return isCpu(d) ? 1 : 4; }
}  // namespace

Gpu::Gpu() : impl_(std::make_unique<Impl>()) {}
Gpu::~Gpu() = default;

Gpu::Impl::~Impl() {
  device.waitIdle();
  imgui.shutdown();
}

Status Gpu::Impl::create(const GpuOptions& options) {
  OSSA_TRY(device.create(options));
  OSSA_TRY(pipelines.create(device, options.eager_pipelines));
  OSSA_TRY(textures.init(device, pipelines));
  OSSA_TRY(meshes.init(device, pipelines));
  OSSA_TRY(environment.create(device));
  PassBuilder builder(device, pipelines);
  recorder.declare(builder, environment);
  auto frame_list = setupPasses(makeFramePasses(), builder);
  if (!frame_list) return frame_list.error();
  frame_passes = std::move(*frame_list);
  auto write_back_list = setupPasses(makeWriteBackPasses(), builder);
  if (!write_back_list) return write_back_list.error();
  write_back_passes = std::move(*write_back_list);
  // Set 0 and the pipeline layout from what the recorder core and both lists declared, before any pipeline.
  auto set0 = deriveFrameSetLayout(builder.frameDecls().bindings);
  if (!set0) return set0.error();
  OSSA_TRY(pipelines.createFrameLayout(*set0));
  OSSA_TRY(recorder.setUp(frame_passes));
  OSSA_TRY(recorder.setUp(write_back_passes));
  OSSA_TRY(frames.create(device, pipelines, builder.frameDecls()));
  const VkSampleCountFlagBits samples = supportedSamples(device, options.msaa > 0 ? options.msaa : defaultSamples(device));
  OSSA_TRY(offscreen.create(device, pipelines, samples));
  if (options.window) OSSA_TRY(window.emplace().create(device, pipelines, options.window, options.vsync, samples));
  return {};
}

bool Gpu::available() {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  VkInstance inst = VK_NULL_HANDLE;
  if (vkCreateInstance(&ci, nullptr, &inst) != VK_SUCCESS) return false;
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(inst, &n, nullptr);
  vkDestroyInstance(inst, nullptr);
  return n > 0;
}

Result<std::unique_ptr<Gpu>> Gpu::create(const GpuOptions& options) {
  std::unique_ptr<Gpu> gpu(new Gpu());
  OSSA_TRY(gpu->impl_->create(options));
  gpu->impl_->self = std::make_shared<Gpu*>(gpu.get());
  return gpu;
}

Status Gpu::setEnvironment(const EnvironmentMaps& maps) {
  impl_->device.waitIdle();
  OSSA_TRY(impl_->environment.set(impl_->device, maps));
  impl_->frames.rewriteSets();
  return {};
}

std::string Gpu::deviceName() const { return impl_->device.properties().deviceName; }
bool Gpu::cpuDevice() const { return isCpu(impl_->device); }
int Gpu::defaultMsaa() const { return defaultSamples(impl_->device); }
ValidationStats Gpu::validationStats() const { return impl_->device.stats(); }
void Gpu::waitIdle() { impl_->device.waitIdle(); }

int Gpu::setMsaa(int samples) {
  const VkSampleCountFlagBits s = supportedSamples(impl_->device, samples);
  if (!impl_->offscreen.setSamples(s)) return msaa();  // failed: the old target stays
  return static_cast<int>(s);
}
int Gpu::msaa() const { return static_cast<int>(impl_->offscreen.samples()); }
int Gpu::maxMsaa() const { return static_cast<int>(supportedSamples(impl_->device, 8)); }

GpuCounters Gpu::counters() const {
  GpuCounters c = impl_->device.counters;
  c.upload_batches = impl_->device.uploads().batchesSubmitted();
  c.meshes = impl_->meshes.live();
  c.textures = impl_->textures.live();
  return c;
}

Result<MeshHandle> Gpu::createMesh(const MeshData& mesh, std::span<const vec4> colors, const MeshLevels* levels) {
  return impl_->meshes.add(impl_->device, mesh, colors, levels);
}

std::uint32_t Gpu::meshLevelCount(MeshHandle mesh) const {
  const GpuMesh* m = impl_->meshes.find(mesh);
  return m ? static_cast<std::uint32_t>(m->levels.size()) : 0;
}

std::uint32_t Gpu::meshVertexCount(MeshHandle mesh) const {
  const GpuMesh* m = impl_->meshes.find(mesh);
  return m ? m->vertex_count : 0;
}

Result<TextureHandle> Gpu::createTexture(const ImageData& image, TextureEncoding encoding) {
  if (!image.found || image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    return makeError(Errc::invalid_argument, "image '" + image.name + "' has no pixels");
  return impl_->textures.add(image.rgba.data(), static_cast<std::uint32_t>(image.width),
                             static_cast<std::uint32_t>(image.height), "ossa.texture." + image.name, encoding);
}

void Gpu::destroyMesh(MeshHandle mesh) {
  if (!impl_->meshes.find(mesh)) return;
  impl_->device.waitIdle();  // no frame in flight may still read it
  impl_->meshes.destroy(mesh);
}

void Gpu::destroyTexture(TextureHandle texture) {
  if (!texture || !impl_->textures.find(texture)) return;
  impl_->device.waitIdle();
  impl_->textures.destroy(texture);
}

Status Gpu::renderOffscreen(const FrameDesc& frame, int width, int height, ImageRgba8* out) {
  Impl& m = *impl_;
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    return makeError(Errc::invalid_argument, "offscreen size must be 1..16384 pixels per side");
  OSSA_TRY(m.offscreen.resize(width, height));
  m.offscreen.setReadBack(out != nullptr);
  FrameInput in;
  in.frame = &frame;
  FrameSlot* slot = nullptr;
  OSSA_TRY(m.recorder.render(m.offscreen, m.frame_passes, in, &slot));
  if (out && slot) {
    OSSA_TRY(m.frames.wait(*slot));
    m.offscreen.readBack(*out);
  }
  return {};
}

Result<std::vector<vec3>> Gpu::skinOnGpu(MeshHandle mesh, std::span<const mat4> palette, PaletteLayout layout,
                                         std::span<const float> morph_weights) {
  Impl& m = *impl_;
  if (!m.device.vertexStores())
    return makeError(Errc::unsupported, "device lacks vertexPipelineStoresAndAtomics; GPU read-back unavailable");
  const GpuMesh* gm = m.meshes.find(mesh);
  if (!gm) return makeError(Errc::invalid_argument, "skinOnGpu: invalid mesh");
  if (palette.empty()) return makeError(Errc::invalid_argument, "skinOnGpu: empty palette");
  OSSA_TRY(m.offscreen.resize(std::max(m.offscreen.width(), 1), std::max(m.offscreen.height(), 1)));
  m.offscreen.setReadBack(false);
  DrawItem draw;
  draw.mesh = mesh;
  draw.joint_count = static_cast<std::uint32_t>(palette.size());
  draw.palette_layout = layout;
  if (gm->morph_channels > 0 && !morph_weights.empty()) draw.morph_stride = static_cast<std::uint32_t>(morph_weights.size());
  FrameDesc frame;
  if (draw.morph_stride > 0) frame.morph_weights = morph_weights;
  frame.view = frame.proj = mat4(1.0f);
  frame.palettes = palette;
  frame.draws = std::span<const DrawItem>(&draw, 1);
  FrameInput in;
  in.frame = &frame;
  in.extras.output_vertices = gm->vertex_count;
  FrameSlot* slot = nullptr;
  OSSA_TRY(m.recorder.render(m.offscreen, m.write_back_passes, in, &slot));
  if (!slot) return makeError(Errc::vulkan, "skinOnGpu: nothing was submitted");
  OSSA_TRY(m.frames.wait(*slot));
  std::vector<vec3> result(gm->vertex_count);
  const FrameBufferHandle output = m.frames.find(kWriteBackOutput);
  if (!output.valid()) return makeError(Errc::unsupported, "skinOnGpu: no pass declares the write-back output");
  const auto* src = static_cast<const vec4*>(slot->buffer(output).buffer.mapped);
  // The GPU buffer may hold the vertices in another order (MeshLevels::vertex_order): back to the mesh's.
  for (std::uint32_t i = 0; i < gm->vertex_count; ++i)
    result[gm->vertex_order.empty() ? i : gm->vertex_order[i]] = vec3(src[i]);
  return result;
}

}  // namespace ossa::gpu
