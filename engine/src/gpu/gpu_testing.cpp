// The test hooks (ossa/gpu/gpu_testing.hpp): failure injection on the Device's counters.
#include "ossa/gpu/gpu_testing.hpp"

#include <cstdlib>
#include <string>

#include "gpu/gpu_impl.hpp"

namespace ossa::gpu::testing {

void injectAllocationFailure(Gpu& gpu, std::int64_t n) { GpuAccess::of(gpu).device.faults.allocations = n < 0 ? -1 : n; }
void injectDeviceLost(Gpu& gpu, std::int64_t n) { GpuAccess::of(gpu).device.faults.submits = n < 0 ? -1 : n; }
void injectSwapchainFailure(Gpu& gpu, std::int64_t n) { GpuAccess::of(gpu).device.faults.swapchains = n < 0 ? -1 : n; }

std::uint64_t pipelineBuilds(Gpu& gpu) { return GpuAccess::of(gpu).pipelines.builds(); }

std::uint32_t textureMipLevels(Gpu& gpu, TextureHandle texture) {
  const GpuTexture* t = texture ? GpuAccess::of(gpu).textures.find(texture) : nullptr;
  return t ? t->image.mip_levels : 0;
}

std::vector<FrameSetBinding> frameSetBindings(Gpu& gpu) {
  std::vector<FrameSetBinding> out;
  for (const VkDescriptorSetLayoutBinding& b : GpuAccess::of(gpu).pipelines.frameBindings())
    out.push_back({b.binding, static_cast<std::uint32_t>(b.descriptorType), b.stageFlags});
  return out;
}

std::vector<PassTransitionInfo> frameTransitions(Gpu& gpu) {
  const PassList& list = GpuAccess::of(gpu).frame_passes;
  std::vector<PassTransitionInfo> out;
  for (std::size_t i = 0; i < list.decls.size(); ++i)
    for (bool after : {false, true})
      for (const ImageTransition& t : after ? list.transitions.after[i] : list.transitions.before[i])
        out.push_back({list.decls[i].name, after, static_cast<std::uint32_t>(t.change.from),
                       static_cast<std::uint32_t>(t.change.to), t.change.src_stage, t.change.dst_stage});
  return out;
}

Status injectFailure(Gpu& gpu, std::string_view spec) {
  const auto colon = spec.find(':');
  long long n = -1;
  if (colon != std::string_view::npos) {
    const std::string num(spec.substr(colon + 1));
    char* end = nullptr;
    n = std::strtoll(num.c_str(), &end, 10);
    if (num.empty() || *end != '\0' || n < 0) n = -1;
  }
  const std::string_view what = spec.substr(0, colon);
  if (n < 0 || (what != "allocation" && what != "device_lost" && what != "swapchain"))
    return makeError(Errc::invalid_argument, "failure injection must be allocation:N, device_lost:N or swapchain:N, got '" +
                                                 std::string(spec) + "'");
  if (what == "allocation") injectAllocationFailure(gpu, n);
  if (what == "device_lost") injectDeviceLost(gpu, n);
  if (what == "swapchain") injectSwapchainFailure(gpu, n);
  return {};
}

}  // namespace ossa::gpu::testing
