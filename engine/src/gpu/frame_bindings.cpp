// The set-0 layout and the passes' image transitions, derived from the declarations.
#include "gpu/frame_bindings.hpp"

#include <algorithm>

#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

const char* typeName(VkDescriptorType t) {
  switch (t) {
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "a storage buffer";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "a uniform buffer";
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return "a combined image sampler";
    default: return "another descriptor type";
  }
}

/// The layout, stages and accesses of an image while used as `use` (`stages`: a sampled read's).
struct UseState {
  VkImageLayout layout;
  VkPipelineStageFlags stages;
  VkAccessFlags access;
};

UseState stateOf(ImageUse use, VkPipelineStageFlags read_stages) {
  switch (use) {
    case ImageUse::depth_attachment:
      return {layoutOf(use), VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
              VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT};
    case ImageUse::color_attachment:
      return {layoutOf(use), VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
              VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT};
    case ImageUse::sampled: break;
  }
  return {layoutOf(use), read_stages, VK_ACCESS_SHADER_READ_BIT};
}

LayoutChange change(const UseState& from, const UseState& to) {
  return {from.layout, to.layout, from.access, to.access, from.stages, to.stages};
}

/// The stages every pass after `writer` reads `image` in (0: none reads it).
VkPipelineStageFlags readStages(std::span<const PassDecl> passes, std::size_t writer, const std::string& image) {
  VkPipelineStageFlags stages = 0;
  for (std::size_t j = writer + 1; j < passes.size(); ++j)
    for (std::size_t r = 0; r < passes[j].reads.size(); ++r)
      if (passes[j].reads[r] == image) stages |= passes[j].readStages(r);
  return stages;
}

}  // namespace

VkImageLayout layoutOf(ImageUse use) {
  switch (use) {
    case ImageUse::depth_attachment: return VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    case ImageUse::color_attachment: return VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    case ImageUse::sampled: break;
  }
  return VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
}

Result<std::vector<VkDescriptorSetLayoutBinding>> deriveFrameSetLayout(std::span<const Set0Binding> bindings) {
  std::vector<VkDescriptorSetLayoutBinding> layout;
  for (std::size_t i = 0; i < bindings.size(); ++i) {
    const Set0Binding& b = bindings[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (bindings[j].binding != b.binding) continue;
      return makeError(Errc::invalid_argument, "set 0 binding " + std::to_string(b.binding) + " is declared twice: as " +
                                                   typeName(bindings[j].type) + " by pass '" + bindings[j].pass +
                                                   "' and as " + typeName(b.type) + " by pass '" + b.pass + "'");
    }
    layout.push_back({b.binding, b.type, 1, b.stages, nullptr});
  }
  std::ranges::sort(layout, {}, &VkDescriptorSetLayoutBinding::binding);
  return layout;
}

Result<PassTransitions> deriveTransitions(std::span<const PassDecl> passes) {
  PassTransitions t;
  t.before.resize(passes.size());
  t.after.resize(passes.size());
  for (std::size_t i = 0; i < passes.size(); ++i) {
    for (const PassImage& img : passes[i].images) {
      if (passes[i].attachments != PassAttachments::own)
        return makeError(Errc::invalid_argument, "pass '" + passes[i].name + "' creates image '" + img.name +
                                                     "' but draws into the target: only a pass with its own "
                                                     "attachments writes images");
      const VkPipelineStageFlags read = readStages(passes, i, img.name);
      const UseState write = stateOf(img.written_as, 0);
      // Between frames the image rests where its readers find it (or as written, when none reads it).
      const UseState rest = read ? stateOf(ImageUse::sampled, read) : write;
      t.initial.push_back({img.image, img.range, change({VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0},
                                                        rest)});
      t.before[i].push_back({img.image, img.range, change(rest, write)});
      if (read) t.after[i].push_back({img.image, img.range, change(write, rest)});
    }
  }
  return t;
}

}  // namespace ossa::gpu
