#pragma once
// The environment's light, computed on the CPU at start-up and uploaded with
// Gpu::setEnvironment: an equirectangular radiance image (the procedural studio or an
// .hdr/.exr file) becomes GGX-prefiltered specular levels (importance sampled), SH9
// irradiance and the split-sum DFG table. docs/rendering.md has the formulas; the
// shaders (shaders/pbr.glsl) read the same mapping, basis and table.
#include <array>
#include <filesystem>

#include "ossa/core/result.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa {

/// The direction of equirectangular coordinates (u, v) in [0, 1]^2 (u: azimuth atan2(z, x),
/// v: polar angle from +Y), and back.
vec3 equirectDirection(float u, float v);
vec2 equirectUv(vec3 d);

/// The real SH9 basis (order 00, 1-1, 10, 11, 2-2, 2-1, 20, 21, 22) at unit direction d.
std::array<float, gpu::kShCoefficients> shBasis(vec3 d);

/// The split-sum DFG terms at (n.v, perceptual roughness), integrated with `samples`
/// GGX-importance samples: x = integral of Fc G_vis (Fc = (1 - v.h)^5), y = integral of G_vis (F = 1).
vec2 integrateDfg(float ndv, float roughness, int samples = 512);
/// The DFG table, size x size texels at (i + 0.5) / size (r, g = integrateDfg).
gpu::FloatImage dfgTable(int size = 32, int samples = 256);

/// SH9 coefficients of the irradiance of `radiance` (equirectangular), divided by pi: the
/// diffuse radiance of a white Lambert surface is sum c_i Y_i(n).
std::array<vec3, gpu::kShCoefficients> irradianceSh(const gpu::FloatImage& radiance);

/// Radiance bilinearly sampled in direction d.
vec3 sampleEquirect(const gpu::FloatImage& img, vec3 d);

/// How big the prefiltered maps are.
struct PrefilterOptions {
  int width = 256;   ///< level 0 (the mirror level and the background), 2:1
  int levels = 6;    ///< roughness 0, 0.2, ... 1
  int samples = 48;  ///< GGX importance samples per texel of level 1, twice as many each level down
                     ///< (read from a box-filtered pyramid of the source)
};

/// The environment's maps from a radiance image.
gpu::EnvironmentMaps environmentMaps(const gpu::FloatImage& radiance, const PrefilterOptions& options = {});

/// The procedural studio: a dim vertical gradient with a soft warm key and a cool fill
/// area light, width x width/2 texels.
gpu::FloatImage studioRadiance(int width = 256);
/// A uniform environment of radiance `value` (the white-furnace test), 8 x 4 texels.
gpu::FloatImage uniformRadiance(float value);

/// Reads an .hdr or .exr file (OpenImageIO) as radiance: equirectangular, 2:1 within 1 %,
/// at most 8192 x 4096; shrunk (box filter) to at most `max_width`. Errors name the file.
Result<gpu::FloatImage> loadRadiance(const std::filesystem::path& path, int max_width = 1024);

}  // namespace ossa
