#pragma once
// Gpu::Impl: the parts of the GPU layer, each in its own file pair, and the
// pass lists. Member order is construction order; destruction runs in reverse,
// so everything goes before the Device it was created from.
#include <memory>
#include <optional>
#include <vector>

#include "gpu/device.hpp"
#include "gpu/environment_images.hpp"
#include "gpu/frame_recorder.hpp"
#include "gpu/frame_slots.hpp"
#include "gpu/imgui_backend.hpp"
#include "gpu/offscreen_target.hpp"
#include "gpu/pass.hpp"
#include "gpu/pipeline_cache.hpp"
#include "gpu/resource_tables.hpp"
#include "gpu/window_target.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

struct Gpu::Impl {
  Device device;                      ///< instance, physical device, queue, memory (declared first, destroyed last)
  PipelineCache pipelines;            ///< layouts, shaders, pipelines per render pass
  MeshTable meshes;
  TextureTable textures;
  EnvironmentImages environment;      ///< the environment's specular map, DFG table and SH9 (setEnvironment)
  FrameSlots frames;                  ///< per frame in flight: command buffer, sync, data buffers
  OffscreenTarget offscreen;
  std::optional<WindowTarget> window;  ///< with GpuOptions::window
  ImGuiBackend imgui;
  PassList frame_passes;              ///< pass_list.cpp, set up (they own what they made: a shadow map)
  PassList write_back_passes;         ///< skinOnGpu
  FrameRecorder recorder{device, frames, pipelines, meshes, textures};
  std::shared_ptr<Gpu*> self;         ///< GpuResources hold it weakly: expires with the Gpu

  ~Impl();
  Status create(const GpuOptions& options);
};

/// The test hooks' way in (gpu_testing.hpp).
struct GpuAccess {
  static Gpu::Impl& of(Gpu& gpu) { return *gpu.impl_; }
};

}  // namespace ossa::gpu
