#pragma once
// EnvironmentImages: the environment's light on the GPU — the prefiltered equirectangular
// specular map (RGBA16F, one computed level per roughness step) and the DFG table (RGBA16F),
// with their samplers (bound in set 0 by the recorder core: frame_data.cpp), and the SH9
// irradiance the frame uniforms carry. Made by Gpu::setEnvironment from EnvironmentMaps; it exists from Gpu::create on
// (black, no compensation), so set 0 is always complete.
#include <array>

#include "gpu/buffers.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::gpu {

class EnvironmentImages {
 public:
  /// The samplers and the neutral maps (black specular, DFG (0, 1), zero SH).
  Status create(Device& dev);
  /// Checks `maps` and replaces the images (the caller waits for the frames in flight and
  /// rewrites the descriptor sets). On failure the old images stay.
  Status set(Device& dev, const EnvironmentMaps& maps);
  VkDescriptorImageInfo specular() const;
  VkDescriptorImageInfo dfg() const;
  /// The last level of the specular map (FrameUniforms::eye.w).
  float lastLevel() const { return float(specular_.mip_levels - 1); }
  const std::array<vec3, kShCoefficients>& irradianceSh() const { return sh_; }

 private:
  Image specular_, dfg_;
  Owned<VkSampler> wrap_sampler_;   ///< the equirectangular map: u repeats, v clamps
  Owned<VkSampler> clamp_sampler_;  ///< the DFG table
  std::array<vec3, kShCoefficients> sh_{};
};

/// Checks an EnvironmentMaps (the errors Gpu::setEnvironment names).
Status checkEnvironment(const EnvironmentMaps& maps);

}  // namespace ossa::gpu
