// PipelineCache: layouts, shader modules, descriptor pool, sampler, and the
// pipelines of each render pass.
#include "gpu/pipeline_cache.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <string>

#include "gpu/render_pass.hpp"
#include "gpu/shaders.hpp"
#include "ossa/gpu/gpu_types.hpp"

namespace ossa::gpu {
namespace {

Result<Owned<VkShaderModule>> makeModule(VkDevice d, const std::uint32_t* code, std::size_t size) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = size;
  ci.pCode = code;
  VkShaderModule m;
  OSSA_VK(vkCreateShaderModule(d, &ci, nullptr, &m), "vkCreateShaderModule");
  return Owned<VkShaderModule>(d, m);
}

Result<Owned<VkDescriptorSetLayout>> makeSetLayout(const Device& dev, std::span<const VkDescriptorSetLayoutBinding> b,
                                                   const char* debug_name) {
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  ci.bindingCount = static_cast<std::uint32_t>(b.size());
  ci.pBindings = b.data();
  VkDescriptorSetLayout l;
  OSSA_VK(vkCreateDescriptorSetLayout(dev.get(), &ci, nullptr, &l), "vkCreateDescriptorSetLayout");
  dev.name(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, l, debug_name);
  return Owned<VkDescriptorSetLayout>(dev.get(), l);
}

struct PipelineDesc {
  VkShaderModule vs, fs;
  VkPipelineLayout layout;
  VkRenderPass pass;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
  bool depth_test = true;
  bool line_vertices = false;
  bool rasterizer_discard = false;
  bool write_back = false;
  bool skin_inputs = true;  ///< joints/weights attributes (static.vert has none)
  bool no_vertices = false; ///< no vertex buffer (ground.vert makes its own)
  bool depth_only = false;  ///< no colour attachment; SHADOW on, depth bias (fs: none, or shadow_cutout.frag)
  bool receive_shadows = false;  ///< lit.frag's RECEIVE_SHADOWS
  bool lod_shading = false;      ///< lit.frag's LOD_SHADING (Program::lit_lod)
  bool blend = false;       ///< alpha blending, depth write off (the blend pass)
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;  ///< the render pass's
  std::int32_t skinning = 0;     ///< skinned.vert's SKINNING: 0 linear, 1 dual quaternions, 2 with scale (PaletteLayout)
};

VkFormat vkFormatOf(VertexFormat f) {
  switch (f) {
    case VertexFormat::float32x2: return VK_FORMAT_R32G32_SFLOAT;
    case VertexFormat::float32x3: return VK_FORMAT_R32G32B32_SFLOAT;
    case VertexFormat::unorm8x4: return VK_FORMAT_R8G8B8A8_UNORM;
    case VertexFormat::uint16x4: return VK_FORMAT_R16G16B16A16_UINT;
    case VertexFormat::unorm16x4: return VK_FORMAT_R16G16B16A16_UNORM;
    case VertexFormat::snorm16x4: return VK_FORMAT_R16G16B16A16_SNORM;
  }
  return VK_FORMAT_UNDEFINED;
}

/// Vertex attributes: the rows of kVertexAttributes (gpu_types.hpp) the vertex program reads
/// (skinned.vert, or static.vert without joints/weights), or LineVertex.
struct VertexInput {
  VkVertexInputBindingDescription binding{};
  std::array<VkVertexInputAttributeDescription, std::size(kVertexAttributes)> attrs{};
  VkPipelineVertexInputStateCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};

  explicit VertexInput(const PipelineDesc& p) {
    std::uint32_t count = 0;
    if (p.line_vertices) {
      binding = {0, sizeof(LineVertex), VK_VERTEX_INPUT_RATE_VERTEX};
      attrs[0] = {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(LineVertex, position)};
      attrs[1] = {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(LineVertex, color)};
      count = 2;
    } else {
      binding = {0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
      const std::uint8_t program = p.skin_inputs ? kSkinnedVert : kStaticVert;
      for (const VertexAttributeDesc& a : kVertexAttributes)
        if (a.programs & program) attrs[count++] = {a.location, 0, vkFormatOf(a.format), a.offset};
    }
    if (p.no_vertices) count = 0;
    info.vertexBindingDescriptionCount = p.no_vertices ? 0 : 1;
    info.pVertexBindingDescriptions = &binding;
    info.vertexAttributeDescriptionCount = count;
    info.pVertexAttributeDescriptions = attrs.data();
  }
  VertexInput(const VertexInput&) = delete;  // info points into this object
  VertexInput& operator=(const VertexInput&) = delete;
};

/// Rasterization, depth, blending and dynamic state of a pipeline.
struct FixedState {
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  VkPipelineColorBlendAttachmentState blend{};
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};

  explicit FixedState(const PipelineDesc& p) {
    ia.topology = p.topology;
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = p.cull;
    // Engine convention: counter-clockwise front faces in a right-handed world.
    // projectionMatrix() flips y, and Vulkan's framebuffer y points down: the two
    // flips cancel, so the screen-space winding of a front face stays counter-clockwise.
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.lineWidth = 1.0f;
    rs.rasterizerDiscardEnable = p.rasterizer_discard ? VK_TRUE : VK_FALSE;
    ms.rasterizationSamples = p.samples;
    ds.depthTestEnable = p.depth_test ? VK_TRUE : VK_FALSE;
    ds.depthWriteEnable = p.depth_test && !p.blend ? VK_TRUE : VK_FALSE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    if (p.depth_only) {  // against acne on the receivers: constant + slope bias
      rs.depthBiasEnable = VK_TRUE;
      rs.depthBiasConstantFactor = 1.25f;
      rs.depthBiasSlopeFactor = 1.75f;
    }
    if (p.blend) {  // straight alpha: c = a x src + (1 - a) x dst, in linear (the sRGB target decodes dst)
      blend.blendEnable = VK_TRUE;
      blend.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
      blend.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      blend.colorBlendOp = VK_BLEND_OP_ADD;
      blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      blend.alphaBlendOp = VK_BLEND_OP_ADD;
    }
    blend.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                           VK_COLOR_COMPONENT_A_BIT;
    cb.attachmentCount = p.depth_only ? 0 : 1;
    cb.pAttachments = &blend;
    dy.dynamicStateCount = 2;
    dy.pDynamicStates = dyn;
  }
  FixedState(const FixedState&) = delete;  // the infos point into this object
  FixedState& operator=(const FixedState&) = delete;
};

Result<Owned<VkPipeline>> buildPipeline(VkDevice d, const PipelineDesc& p) {
  const VkSpecializationMapEntry entries[5] = {{0, 0, sizeof(VkBool32)},
                                               {1, sizeof(VkBool32), sizeof(VkBool32)},
                                               {2, 2 * sizeof(VkBool32), sizeof(VkBool32)},
                                               {3, 3 * sizeof(VkBool32), sizeof(std::int32_t)},
                                               {4, 4 * sizeof(VkBool32), sizeof(VkBool32)}};
  // WRITE_BACK, SHADOW, RECEIVE_SHADOWS, SKINNING (an int, 4 bytes like the bools), LOD_SHADING
  const std::uint32_t constants[5] = {p.write_back ? VK_TRUE : VK_FALSE, p.depth_only ? VK_TRUE : VK_FALSE,
                                      p.receive_shadows ? VK_TRUE : VK_FALSE, static_cast<std::uint32_t>(p.skinning),
                                      p.lod_shading ? VK_TRUE : VK_FALSE};
  const VkSpecializationInfo spec{5, entries, sizeof(constants), constants};
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0].sType = stages[1].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = p.vs;
  stages[0].pName = "main";
  stages[0].pSpecializationInfo = &spec;  // ids a shader does not declare are ignored
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = p.fs;
  stages[1].pName = "main";
  stages[1].pSpecializationInfo = &spec;
  const VertexInput vi(p);
  const FixedState fs(p);
  const bool raster = !p.rasterizer_discard;
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  ci.stageCount = raster && p.fs != VK_NULL_HANDLE ? 2 : 1;
  ci.pStages = stages;
  ci.pVertexInputState = &vi.info;
  ci.pInputAssemblyState = &fs.ia;
  ci.pViewportState = raster ? &fs.vp : nullptr;
  ci.pRasterizationState = &fs.rs;
  ci.pMultisampleState = raster ? &fs.ms : nullptr;
  ci.pDepthStencilState = raster ? &fs.ds : nullptr;
  ci.pColorBlendState = raster ? &fs.cb : nullptr;
  ci.pDynamicState = raster ? &fs.dy : nullptr;
  ci.layout = p.layout;
  ci.renderPass = p.pass;
  ci.subpass = 0;
  VkPipeline pipe;
  OSSA_VK(vkCreateGraphicsPipelines(d, VK_NULL_HANDLE, 1, &ci, nullptr, &pipe), "vkCreateGraphicsPipelines");
  return Owned<VkPipeline>(d, pipe);
}

}  // namespace

Status PipelineCache::create(Device& dev, bool eager) {
  dev_ = &dev;
  eager_ = eager;
  pipelines_.reserve(512);  // every key of a few render passes: finds and inserts never rehash
  OSSA_TRY(createSetLayouts());
  VkDevice d = dev.get();
  VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 64 + 1024},  // + a set per morphed mesh
                                   {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 32},
                                   {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kMaterialSlots * 1024 + 32}};  // material sets
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  pi.maxSets = 2048 + 32;
  pi.poolSizeCount = 3;
  pi.pPoolSizes = sizes;
  VkDescriptorPool p;
  OSSA_VK(vkCreateDescriptorPool(d, &pi, nullptr, &p), "vkCreateDescriptorPool");
  pool_ = Owned<VkDescriptorPool>(d, p);
  dev.name(VK_OBJECT_TYPE_DESCRIPTOR_POOL, p, "ossa.descriptor_pool");

  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;  // trilinear over the textures' mip chains
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  si.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler s;
  OSSA_VK(vkCreateSampler(d, &si, nullptr, &s), "vkCreateSampler");
  sampler_ = Owned<VkSampler>(d, s);
  dev.name(VK_OBJECT_TYPE_SAMPLER, s, "ossa.sampler");
  return createShaderModules();
}

Status PipelineCache::createFrameLayout(std::span<const VkDescriptorSetLayoutBinding> frame) {
  if (layout_) return makeError(Errc::invalid_argument, "the pipeline layout is made once");
  auto l0 = makeSetLayout(*dev_, frame, "ossa.set0_layout(frame)");
  if (!l0) return l0.error();
  set0_layout_ = std::move(*l0);
  set0_bindings_.assign(frame.begin(), frame.end());
  VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(DrawConstants)};
  VkDescriptorSetLayout sets[3] = {set0_layout_.get(), set1_layout_.get(), set2_layout_.get()};
  VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  ci.setLayoutCount = 3;
  ci.pSetLayouts = sets;
  ci.pushConstantRangeCount = 1;
  ci.pPushConstantRanges = &range;
  VkPipelineLayout l;
  OSSA_VK(vkCreatePipelineLayout(dev_->get(), &ci, nullptr, &l), "vkCreatePipelineLayout");
  layout_ = Owned<VkPipelineLayout>(dev_->get(), l);
  dev_->name(VK_OBJECT_TYPE_PIPELINE_LAYOUT, l, "ossa.pipeline_layout");
  if (eager_)
    for (const auto& set : sets_) OSSA_TRY(warm(*set));  // the sets the passes made in their setup()
  return {};
}

Status PipelineCache::createSetLayouts() {
  constexpr VkShaderStageFlags vs = VK_SHADER_STAGE_VERTEX_BIT;
  // Set 1, per material: its textures in MaterialSlot order (base colour, metallic-roughness,
  // normal, occlusion, emission; TextureTable's material sets).
  std::array<VkDescriptorSetLayoutBinding, kMaterialSlots> material{};
  for (std::uint32_t b = 0; b < kMaterialSlots; ++b)
    material[b] = {b, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  auto l1 = makeSetLayout(*dev_, material, "ossa.set1_layout(material)");
  if (!l1) return l1.error();
  set1_layout_ = std::move(*l1);
  const VkDescriptorSetLayoutBinding morph[1] = {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, vs, nullptr}};
  auto l2 = makeSetLayout(*dev_, morph, "ossa.set2_layout(morph)");
  if (!l2) return l2.error();
  set2_layout_ = std::move(*l2);
  return {};
}

Status PipelineCache::createShaderModules() {
  struct Src { Owned<VkShaderModule>* dst; const std::uint32_t* code; std::size_t size; const char* n; };
  Src srcs[] = {{&skinned_vs_, ossa_spv_skinned_vert, ossa_spv_skinned_vert_size, "skinned.vert"},
                {&static_vs_, ossa_spv_static_vert, ossa_spv_static_vert_size, "static.vert"},
                {&lit_fs_, ossa_spv_lit_frag, ossa_spv_lit_frag_size, "lit.frag"},
                {&shadow_cutout_fs_, ossa_spv_shadow_cutout_frag, ossa_spv_shadow_cutout_frag_size,
                 "shadow_cutout.frag"}};
  for (auto& s : srcs) {
    auto m = makeModule(dev_->get(), s.code, s.size);
    if (!m) return m.error();
    *s.dst = std::move(*m);
    dev_->name(VK_OBJECT_TYPE_SHADER_MODULE, s.dst->get(), s.n);
  }
  return {};
}

Result<VkDescriptorSet> PipelineCache::allocateSet(VkDescriptorSetLayout layout, const std::string& debug_name) {
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = pool_.get();
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  VkDescriptorSet set;
  OSSA_VK(vkAllocateDescriptorSets(dev_->get(), &ai, &set), "vkAllocateDescriptorSets (" + debug_name + ")");
  dev_->name(VK_OBJECT_TYPE_DESCRIPTOR_SET, set, debug_name);
  return set;
}

PipelineKey PipelineSet::complete(PipelineKey key) const {
  key.depth_only = depth_only;
  key.samples = static_cast<std::uint8_t>(depth_only ? 1 : samples);
  return key.normalized();
}

VkPipeline PipelineSet::get(PipelineKey key) const { return cache->find(pass, complete(key)); }

VkPipeline PipelineCache::find(VkRenderPass pass, PipelineKey key) const {
  const auto it = pipelines_.find(Slot{key.pack(), pass});
  return it == pipelines_.end() ? VK_NULL_HANDLE : it->second.get();
}

Result<Owned<VkPipeline>> PipelineCache::build(PipelineKey key, VkRenderPass pass) const {
  const bool skinned_vs = key.vertex == VertexSource::skinned;
  PipelineDesc p{skinned_vs ? skinned_vs_.get() : static_vs_.get(), lit_fs_.get(), layout_.get(), pass,
                 VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST,
                 key.cull == CullMode::back ? VkCullModeFlags(VK_CULL_MODE_BACK_BIT) : VkCullModeFlags(VK_CULL_MODE_NONE)};
  p.skin_inputs = skinned_vs;
  p.receive_shadows = key.receive_shadows;
  p.lod_shading = key.program == Program::lit_lod && !key.depth_only;
  p.blend = key.alpha == AlphaMode::blend && !key.depth_only;
  p.samples = static_cast<VkSampleCountFlagBits>(key.samples);
  p.skinning = static_cast<std::int32_t>(key.skinning);
  p.depth_only = key.depth_only;  // the cutout alpha-tests in shadow_cutout.frag; opaque has no fragment stage
  if (key.depth_only) p.fs = key.alpha == AlphaMode::opaque ? VK_NULL_HANDLE : shadow_cutout_fs_.get();
  if (key.program == Program::write_back) {
    if (!dev_->vertexStores()) return Owned<VkPipeline>();  // unsupported: left empty
    p.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
    p.rasterizer_discard = true;
    p.write_back = true;
  } else if (!isMeshProgram(key.program)) {
    const std::size_t i = static_cast<std::size_t>(key.program) - static_cast<std::size_t>(Program::added);
    if (i >= programs_.size()) return makeError(Errc::invalid_argument, "pipeline key" + key.name() + ": no such program");
    const AddedProgram& a = programs_[i];
    p.vs = a.vs.get();
    p.fs = a.fs.get();
    p.topology = a.topology;
    p.depth_test = a.depth_test;
    p.line_vertices = key.vertex == VertexSource::lines;
    p.no_vertices = key.vertex == VertexSource::none;
  }
  return buildPipeline(dev_->get(), p);
}

Result<PipelineKey> PipelineCache::addProgram(const ProgramDesc& desc) {
  const auto index = static_cast<int>(Program::added) + static_cast<int>(programs_.size());
  if (index >= kMaxPrograms) return makeError(Errc::invalid_argument, std::string("too many programs at '") + desc.name + "'");
  AddedProgram a;
  a.name = desc.name;
  const auto makeStage = [&](const ShaderCode* code, Owned<VkShaderModule>& dst, const char* stage) -> Status {
    auto m = makeModule(dev_->get(), code->words, code->bytes);
    if (!m) return m.error();
    dst = std::move(*m);
    dev_->name(VK_OBJECT_TYPE_SHADER_MODULE, dst.get(), a.name + stage);
    return {};
  };
  OSSA_TRY(makeStage(desc.vertex_code, a.vs, ".vert"));
  OSSA_TRY(makeStage(desc.fragment_code, a.fs, ".frag"));
  a.key = programKey(static_cast<Program>(index), desc.vertex);
  a.topology = desc.topology;
  a.depth_test = desc.depth_test;
  programs_.push_back(std::move(a));
  return programs_.back().key;
}

Status PipelineCache::require(const PipelineSet& set, PipelineKey key) {
  if (!layout_) return makeError(Errc::invalid_argument, "pipeline" + key.name() + " asked for before the pipeline layout");
  key = set.complete(key);
  const Slot slot{key.pack(), set.pass};
  if (pipelines_.contains(slot)) return {};
  auto p = build(key, set.pass);
  if (!p) return p.error();
  ++builds_;
  const bool added = key.program >= Program::added;
  const std::string program = added ? "." + programs_[std::size_t(key.program) - std::size_t(Program::added)].name : "";
  if (*p) dev_->name(VK_OBJECT_TYPE_PIPELINE, p->get(), set.tag + program + key.name());
  pipelines_.emplace(slot, std::move(*p));
  return {};
}

Status PipelineCache::warm(const PipelineSet& set) {
  constexpr PaletteLayout layouts[] = {PaletteLayout::matrices, PaletteLayout::dual_quaternions,
                                       PaletteLayout::dual_quaternions_scaled};
  for (int v = 0; v < 4; ++v) {  // static, then skinned with each method
    const bool skinned = v > 0;
    const PaletteLayout layout = layouts[skinned ? v - 1 : 0];
    if (set.depth_only) {
      for (AlphaMode a : {AlphaMode::opaque, AlphaMode::mask}) OSSA_TRY(require(set, meshKey(skinned, layout, false, a, false)));
      continue;
    }
    for (bool shadows : {false, true}) {
      OSSA_TRY(require(set, meshKey(skinned, layout, true, AlphaMode::opaque, shadows)));
      OSSA_TRY(require(set, meshKey(skinned, layout, false, AlphaMode::opaque, shadows)));
      OSSA_TRY(require(set, meshKey(skinned, layout, false, AlphaMode::blend, shadows)));
    }
    if (skinned) {
      PipelineKey wb = programKey(Program::write_back, VertexSource::skinned);
      wb.skinning = layout;
      OSSA_TRY(require(set, wb));
    }
  }
  if (set.depth_only) return {};
  for (const AddedProgram& p : programs_) OSSA_TRY(require(set, p.key));
  return {};
}

Result<const PipelineSet*> PipelineCache::forPass(VkRenderPass pass, const char* tag, bool depth_only,
                                                  VkSampleCountFlagBits samples) {
  for (const auto& s : sets_)
    if (s->pass == pass && s->samples == samples) return s.get();
  auto set = std::make_unique<PipelineSet>();
  set->pass = pass;
  set->samples = samples;
  set->depth_only = depth_only;
  set->tag = tag;
  set->cache = this;
  if (eager_ && layout_) {  // sets made before the layout are warmed by createFrameLayout
    if (auto st = warm(*set); !st) {
      release(pass);
      return st.error();
    }
  }
  sets_.push_back(std::move(set));
  return sets_.back().get();
}

void PipelineCache::release(VkRenderPass pass) {
  std::erase_if(pipelines_, [pass](const auto& p) { return p.first.pass == pass; });
  std::erase_if(sets_, [pass](const auto& s) { return s->pass == pass; });
}

Status replaceColorDepthPass(const Device& dev, PipelineCache& cache, VkFormat color, VkImageLayout final_layout,
                             VkSampleCountFlagBits samples, const char* debug_name, const char* tag,
                             Owned<VkRenderPass>& pass, const PipelineSet*& pipelines) {
  auto made = createColorDepthPass(dev, color, final_layout, samples, debug_name);
  if (!made) return made.error();
  auto set = cache.forPass(made->get(), tag, false, samples);
  if (!set) {
    cache.release(made->get());
    return set.error();
  }
  if (pass) cache.release(pass.get());
  pass = std::move(*made);
  pipelines = *set;
  return {};
}

Result<Owned<VkRenderPass>> createColorDepthPass(const Device& dev, VkFormat color, VkImageLayout final_layout,
                                                 VkSampleCountFlagBits samples, const char* debug_name) {
  const bool msaa = samples != VK_SAMPLE_COUNT_1_BIT;
  VkAttachmentDescription att[3] = {
      clearedAttachment(color, samples, msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE,
                        msaa ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : final_layout),
      clearedAttachment(VK_FORMAT_D32_SFLOAT, samples, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                        VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL),
      // the resolve target: what is read back or presented
      clearedAttachment(color, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_STORE_OP_STORE, final_layout)};
  att[2].loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // the resolve writes all of it; it has no clear value
  VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkAttachmentReference resolve_ref{2, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &color_ref;
  sub.pResolveAttachments = msaa ? &resolve_ref : nullptr;
  sub.pDepthStencilAttachment = &depth_ref;
  VkSubpassDependency deps[2]{};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                         VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  deps[0].srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  return createRenderPass(dev, std::span(att, msaa ? 3 : 2), sub, deps, debug_name);
}

}  // namespace ossa::gpu
