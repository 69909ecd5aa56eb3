// EnvironmentImages: the environment's specular map and DFG table, uploaded as RGBA16F.
#include "gpu/environment_images.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <glm/gtc/packing.hpp>

namespace ossa::gpu {
namespace {

constexpr VkFormat kFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr int kMaxWidth = 4096;

Result<Owned<VkSampler>> makeSampler(Device& dev, VkSamplerAddressMode u, const char* name) {
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  si.addressModeU = u;
  si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler s;
  OSSA_VK(vkCreateSampler(dev.get(), &si, nullptr, &s), "vkCreateSampler");
  dev.name(VK_OBJECT_TYPE_SAMPLER, s, name);
  return Owned<VkSampler>(dev.get(), s);
}

/// `levels` as one RGBA16F image with a level each.
Result<Image> upload(Device& dev, std::span<const FloatImage> levels, const std::string& name) {
  const auto w = static_cast<std::uint32_t>(levels[0].width), h = static_cast<std::uint32_t>(levels[0].height);
  auto img = createImage(dev, w, h, kFormat, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT, name, static_cast<std::uint32_t>(levels.size()));
  if (!img) return img.error();
  std::vector<std::vector<std::uint16_t>> halves(levels.size());
  std::vector<std::span<const std::byte>> bytes(levels.size());
  for (std::size_t i = 0; i < levels.size(); ++i) {
    halves[i].resize(levels[i].rgba.size());
    for (std::size_t k = 0; k < halves[i].size(); ++k) halves[i][k] = glm::packHalf1x16(levels[i].rgba[k]);
    bytes[i] = std::as_bytes(std::span<const std::uint16_t>(halves[i]));
  }
  OSSA_TRY(uploadLevels(dev, *img, bytes));
  return img;
}

Status checkImage(const FloatImage& img, int w, int h, const char* what) {
  if (img.width != w || img.height != h || img.rgba.size() != std::size_t(w) * std::size_t(h) * 4)
    return makeError(Errc::invalid_argument, std::string("environment: ") + what + " is not " + std::to_string(w) +
                                                 " x " + std::to_string(h) + " RGBA texels");
  for (float v : img.rgba)
    if (!std::isfinite(v) || v < 0.0f || v > 65504.0f)
      return makeError(Errc::invalid_argument, std::string("environment: ") + what + " has a texel that is negative, not finite or past half-float range");
  return {};
}

}  // namespace

Status checkEnvironment(const EnvironmentMaps& maps) {
  if (maps.specular.empty() || maps.specular[0].width < 1 || maps.specular[0].width > kMaxWidth ||
      maps.specular[0].width != 2 * maps.specular[0].height)
    return makeError(Errc::invalid_argument, "environment: the specular map must be 2:1 and at most 4096 x 2048");
  if (maps.specular.size() > 16) return makeError(Errc::invalid_argument, "environment: more than 16 specular levels");
  int w = maps.specular[0].width, h = maps.specular[0].height;
  for (std::size_t i = 0; i < maps.specular.size(); ++i, w = std::max(w / 2, 1), h = std::max(h / 2, 1))
    OSSA_TRY(checkImage(maps.specular[i], w, h, ("specular level " + std::to_string(i)).c_str()));
  if (maps.dfg.width < 1 || maps.dfg.width > 256) return makeError(Errc::invalid_argument, "environment: the DFG table must be 1 to 256 texels square");
  OSSA_TRY(checkImage(maps.dfg, maps.dfg.width, maps.dfg.width, "the DFG table"));
  for (const vec3& c : maps.irradiance_sh)
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
      return makeError(Errc::invalid_argument, "environment: an irradiance coefficient is not finite");
  return {};
}

Status EnvironmentImages::create(Device& dev) {
  auto wrap = makeSampler(dev, VK_SAMPLER_ADDRESS_MODE_REPEAT, "ossa.environment.sampler");
  if (!wrap) return wrap.error();
  wrap_sampler_ = std::move(*wrap);
  auto clamp = makeSampler(dev, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, "ossa.dfg.sampler");
  if (!clamp) return clamp.error();
  clamp_sampler_ = std::move(*clamp);
  EnvironmentMaps neutral;
  neutral.specular = {FloatImage{2, 1, std::vector<float>(8, 0.0f)}, FloatImage{1, 1, std::vector<float>(4, 0.0f)}};
  neutral.dfg = FloatImage{1, 1, {0.0f, 1.0f, 0.0f, 0.0f}};
  return set(dev, neutral);
}

Status EnvironmentImages::set(Device& dev, const EnvironmentMaps& maps) {
  OSSA_TRY(checkEnvironment(maps));
  auto specular = upload(dev, maps.specular, "ossa.environment.specular");
  if (!specular) return specular.error();
  auto dfg = upload(dev, std::span<const FloatImage>(&maps.dfg, 1), "ossa.environment.dfg");
  if (!dfg) return dfg.error();
  specular_ = std::move(*specular);
  dfg_ = std::move(*dfg);
  sh_ = maps.irradiance_sh;
  return {};
}

VkDescriptorImageInfo EnvironmentImages::specular() const {
  return {wrap_sampler_.get(), specular_.view.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
}

VkDescriptorImageInfo EnvironmentImages::dfg() const {
  return {clamp_sampler_.get(), dfg_.view.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
}

}  // namespace ossa::gpu
