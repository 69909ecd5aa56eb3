// The environment's maps on the CPU: DFG table, SH9 irradiance, GGX-prefiltered levels,
// the procedural studio. Formulas: docs/rendering.md; the shaders' twins: shaders/pbr.glsl.
#include "ossa/render/environment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "ossa/assets/image_io.hpp"

namespace ossa {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

/// The i-th of n Hammersley points in [0, 1)^2.
vec2 hammersley(std::uint32_t i, std::uint32_t n) {
  std::uint32_t b = i;
  b = (b << 16u) | (b >> 16u);
  b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
  b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
  b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
  b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
  return {float(i) / float(n), float(b) * 2.3283064365386963e-10f};
}

/// A GGX-distributed half vector (alpha `a`) around +Z for the point xi.
vec3 sampleGgx(vec2 xi, float a) {
  const float phi = 2.0f * kPi * xi.x;
  const float cos_t = std::sqrt((1.0f - xi.y) / (1.0f + (a * a - 1.0f) * xi.y));
  const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
  return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
}

float distributionGgx(float ndh, float a) {
  const float a2 = a * a, f = ndh * ndh * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * f * f);
}

float visibilitySmithGgx(float ndl, float ndv, float a) {
  const float a2 = a * a;
  const float s = ndl * std::sqrt(ndv * ndv * (1.0f - a2) + a2) + ndv * std::sqrt(ndl * ndl * (1.0f - a2) + a2);
  return s > 0.0f ? 0.5f / s : 0.0f;
}

/// An orthonormal basis (t, b, n) around unit n.
mat3 basisAround(vec3 n) {
  const vec3 up = std::abs(n.y) < 0.999f ? vec3(0, 1, 0) : vec3(1, 0, 0);
  const vec3 t = glm::normalize(glm::cross(up, n));
  return mat3(t, glm::cross(n, t), n);
}

gpu::FloatImage blank(int w, int h) { return {w, h, std::vector<float>(std::size_t(w) * h * 4, 0.0f)}; }

vec3 texel(const gpu::FloatImage& img, int x, int y) {
  x = ((x % img.width) + img.width) % img.width;
  y = std::clamp(y, 0, img.height - 1);
  const float* p = &img.rgba[(std::size_t(y) * img.width + x) * 4];
  return {p[0], p[1], p[2]};
}

void store(gpu::FloatImage& img, int x, int y, vec3 c) {
  float* p = &img.rgba[(std::size_t(y) * img.width + x) * 4];
  p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 1.0f;
}

/// Half of `img` (2x2 box), at least 1 x 1.
gpu::FloatImage halve(const gpu::FloatImage& img) {
  gpu::FloatImage out = blank(std::max(img.width / 2, 1), std::max(img.height / 2, 1));
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      store(out, x, y,
            0.25f * (texel(img, 2 * x, 2 * y) + texel(img, 2 * x + 1, 2 * y) + texel(img, 2 * x, 2 * y + 1) +
                     texel(img, 2 * x + 1, 2 * y + 1)));
  return out;
}

/// `img` and its halvings down to 1 texel high.
std::vector<gpu::FloatImage> pyramid(const gpu::FloatImage& img) {
  std::vector<gpu::FloatImage> p{img};
  while (p.back().height > 1) p.push_back(halve(p.back()));
  return p;
}

/// Trilinear sample of a pyramid at level `lod`, at most the last level 16 texels high: the
/// box-filtered halvings weight every row alike, which coarser than that biases the mean
/// toward the poles.
vec3 samplePyramid(const std::vector<gpu::FloatImage>& p, vec3 d, float lod) {
  std::size_t last = 0;
  while (last + 1 < p.size() && p[last + 1].height >= 16) ++last;
  lod = std::clamp(lod, 0.0f, float(last));
  const auto i = std::size_t(lod);
  const vec3 a = sampleEquirect(p[i], d);
  if (i + 1 >= p.size()) return a;
  return glm::mix(a, sampleEquirect(p[i + 1], d), lod - float(i));
}

/// Level `level` (perceptual roughness r) of the prefiltered map, w x h: N = V = R, GGX
/// importance sampling weighted by n.l, each sample read from the pyramid at the level whose
/// texel matches the sample's solid angle (filtered importance sampling).
gpu::FloatImage prefilterLevel(const std::vector<gpu::FloatImage>& src, int w, int h, float r, int samples) {
  gpu::FloatImage out = blank(w, h);
  const float a = std::max(r * r, 1e-4f);
  const float texel_solid_angle = 4.0f * kPi / float(src[0].width * src[0].height);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const vec3 n = equirectDirection((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h));
      const mat3 tbn = basisAround(n);
      vec3 sum(0.0f);
      float weight = 0.0f;
      for (int i = 0; i < samples; ++i) {
        const vec3 hv = tbn * sampleGgx(hammersley(std::uint32_t(i), std::uint32_t(samples)), a);
        const float ndh = glm::dot(n, hv);
        const vec3 l = 2.0f * ndh * hv - n;
        const float ndl = glm::dot(n, l);
        if (ndl <= 0.0f) continue;
        const float pdf = distributionGgx(std::max(ndh, 0.0f), a) * 0.25f;
        const float sample_solid_angle = 1.0f / (float(samples) * pdf + 1e-6f);
        const float lod = 0.5f * std::log2(sample_solid_angle / texel_solid_angle) + 1.0f;
        sum += samplePyramid(src, l, lod) * ndl;
        weight += ndl;
      }
      store(out, x, y, weight > 0.0f ? sum / weight : vec3(0.0f));
    }
  return out;
}

/// `img` resampled to w x h (from the pyramid level just above that size).
gpu::FloatImage resample(const std::vector<gpu::FloatImage>& p, int w, int h) {
  std::size_t i = 0;
  while (i + 1 < p.size() && p[i + 1].width >= w) ++i;
  if (p[i].width == w && p[i].height == h) return p[i];
  gpu::FloatImage out = blank(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      store(out, x, y, sampleEquirect(p[i], equirectDirection((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h))));
  return out;
}

/// A soft round light: `radiance` inside `radius` radians of `axis`, fading over as much again.
vec3 softbox(vec3 d, vec3 axis, float radius, vec3 radiance) {
  const float angle = std::acos(std::clamp(glm::dot(d, glm::normalize(axis)), -1.0f, 1.0f));
  const float t = std::clamp((2.0f * radius - angle) / radius, 0.0f, 1.0f);
  return radiance * (t * t * (3.0f - 2.0f * t));
}

}  // namespace

vec3 equirectDirection(float u, float v) {
  const float phi = (u - 0.5f) * 2.0f * kPi, theta = v * kPi;
  return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

vec2 equirectUv(vec3 d) {
  return {std::atan2(d.z, d.x) / (2.0f * kPi) + 0.5f, std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPi};
}

std::array<float, gpu::kShCoefficients> shBasis(vec3 d) {
  return {0.282095f, 0.488603f * d.y, 0.488603f * d.z, 0.488603f * d.x, 1.092548f * d.x * d.y,
          1.092548f * d.y * d.z, 0.315392f * (3.0f * d.z * d.z - 1.0f), 1.092548f * d.x * d.z,
          0.546274f * (d.x * d.x - d.y * d.y)};
}

vec2 integrateDfg(float ndv, float roughness, int samples) {
  ndv = std::clamp(ndv, 1e-4f, 1.0f);
  const float a = roughness * roughness;
  const vec3 v(std::sqrt(1.0f - ndv * ndv), 0.0f, ndv);
  vec2 sum(0.0f);
  for (int i = 0; i < samples; ++i) {
    const vec3 h = sampleGgx(hammersley(std::uint32_t(i), std::uint32_t(samples)), a);
    const float vdh = glm::dot(v, h);
    const vec3 l = 2.0f * vdh * h - v;
    const float ndl = l.z, ndh = h.z;
    if (ndl <= 0.0f || vdh <= 0.0f) continue;
    // f n.l / pdf with f = D G_vis F and pdf = D n.h / (4 v.h): G_vis 4 v.h n.l / n.h.
    const float gv = visibilitySmithGgx(ndl, ndv, a) * 4.0f * vdh * ndl / ndh;
    const float fc = std::pow(1.0f - vdh, 5.0f);
    sum += vec2(fc * gv, gv);
  }
  return sum / float(samples);
}

gpu::FloatImage dfgTable(int size, int samples) {
  gpu::FloatImage t = blank(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const vec2 v = integrateDfg((float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size), samples);
      store(t, x, y, vec3(v, 0.0f));
    }
  return t;
}

vec3 sampleEquirect(const gpu::FloatImage& img, vec3 d) {
  const vec2 uv = equirectUv(d);
  const float fx = uv.x * float(img.width) - 0.5f, fy = uv.y * float(img.height) - 0.5f;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const float tx = fx - float(x0), ty = fy - float(y0);
  const vec3 top = glm::mix(texel(img, x0, y0), texel(img, x0 + 1, y0), tx);
  const vec3 bottom = glm::mix(texel(img, x0, y0 + 1), texel(img, x0 + 1, y0 + 1), tx);
  return glm::mix(top, bottom, ty);
}

std::array<vec3, gpu::kShCoefficients> irradianceSh(const gpu::FloatImage& radiance) {
  // Integrated over a fixed 128 x 64 grid of directions (the image sampled bilinearly), fine
  // enough that the discrete basis stays orthogonal for any image size; the grid's solid
  // angles sum to 4 pi only in the limit, so they are normalized.
  constexpr int kW = 128, kH = 64;
  std::array<vec3, gpu::kShCoefficients> c{};
  double total = 0.0;
  for (int y = 0; y < kH; ++y) {
    const float v = (float(y) + 0.5f) / float(kH);
    const float solid_angle = (2.0f * kPi / float(kW)) * (kPi / float(kH)) * std::sin(v * kPi);
    total += double(solid_angle) * kW;
    for (int x = 0; x < kW; ++x) {
      const vec3 d = equirectDirection((float(x) + 0.5f) / float(kW), v);
      const auto basis = shBasis(d);
      const vec3 l = sampleEquirect(radiance, d) * solid_angle;
      for (int i = 0; i < gpu::kShCoefficients; ++i) c[i] += l * basis[i];
    }
  }
  // Irradiance is radiance convolved with the clamped cosine: A_l = pi, 2pi/3, pi/4; then / pi.
  constexpr float kBand[3] = {1.0f, 2.0f / 3.0f, 0.25f};
  const float norm = float(4.0 * double(kPi) / total);
  for (int i = 0; i < gpu::kShCoefficients; ++i) c[i] *= norm * kBand[i == 0 ? 0 : (i < 4 ? 1 : 2)];
  return c;
}

gpu::EnvironmentMaps environmentMaps(const gpu::FloatImage& radiance, const PrefilterOptions& options) {
  const std::vector<gpu::FloatImage> src = pyramid(radiance);
  gpu::EnvironmentMaps maps;
  int w = options.width, h = std::max(options.width / 2, 1);
  maps.specular.push_back(resample(src, w, h));
  for (int i = 1; i < options.levels; ++i) {
    w = std::max(w / 2, 1), h = std::max(h / 2, 1);
    // Twice the samples per level down (a quarter of the texels): wider lobes, same noise.
    maps.specular.push_back(prefilterLevel(src, w, h, float(i) / float(options.levels - 1), options.samples << (i - 1)));
  }
  std::size_t small = 0;  // SH from the level closest above 128 texels across: plenty for bands 0-2
  while (small + 1 < src.size() && src[small + 1].width >= 128) ++small;
  maps.irradiance_sh = irradianceSh(src[small]);
  maps.dfg = dfgTable();
  return maps;
}

gpu::FloatImage studioRadiance(int width) {
  const int height = std::max(width / 2, 1);
  gpu::FloatImage img = blank(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const vec3 d = equirectDirection((float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height));
      const float up = d.y;
      vec3 c = up >= 0.0f ? glm::mix(vec3(0.16f, 0.17f, 0.19f), vec3(0.30f, 0.32f, 0.36f), up)
                          : glm::mix(vec3(0.12f, 0.12f, 0.12f), vec3(0.05f, 0.05f, 0.05f), std::min(-up * 4.0f, 1.0f));
      c += softbox(d, vec3(-0.6f, 0.55f, 0.6f), 0.28f, vec3(4.0f, 3.8f, 3.5f));  // key, front left, above
      c += softbox(d, vec3(0.8f, 0.25f, 0.45f), 0.35f, vec3(1.1f, 1.2f, 1.4f));  // fill, right, low
      c += softbox(d, vec3(0.1f, 0.7f, -0.7f), 0.22f, vec3(2.0f));              // rim, behind
      store(img, x, y, c);
    }
  return img;
}

gpu::FloatImage uniformRadiance(float value) {
  gpu::FloatImage img = blank(8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) store(img, x, y, vec3(value));
  return img;
}

Result<gpu::FloatImage> loadRadiance(const std::filesystem::path& path, int max_width) {
  constexpr std::uint64_t kMaxPixels = 8192ull * 4096ull;
  auto file = loadImageFloat(path, kMaxPixels);
  if (!file) return file.error();
  const int w = file->width, h = file->height;
  if (std::abs(float(w) - 2.0f * float(h)) > 0.01f * float(w))
    return makeError(Errc::invalid_data, path.string() + ": an environment is an equirectangular image, 2:1 wide; this one is " +
                                             std::to_string(w) + "x" + std::to_string(h));
  gpu::FloatImage img = blank(w, h);
  const int nc = file->channels;
  for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i)
    for (int k = 0; k < 3; ++k) {
      const float v = file->pixels[i * std::size_t(nc) + std::size_t(nc >= 3 ? k : 0)];
      img.rgba[i * 4 + std::size_t(k)] = std::isfinite(v) ? std::clamp(v, 0.0f, 65504.0f) : 0.0f;  // NaN, inf: dark
    }
  while (img.width > max_width) img = halve(img);
  return img;
}

}  // namespace ossa
