// What the passes declare through PassBuilder (engine/src/gpu/pass.hpp, frame_bindings.hpp),
// and what is derived from it without a device: set 0's layout (exactly the declared bindings;
// a binding declared twice is an error naming both passes), the order check (a pass reading
// an image nobody makes), and the image transitions between a writer and its readers.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gpu/pass.hpp"
#include "gpu/staging_ring.hpp"  // Device holds one: complete for the Device the builder is given

namespace ossa::gpu {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// A pass whose setup() is a function of the test's: it declares and makes nothing else.
class DeclaringPass final : public Pass {
 public:
  explicit DeclaringPass(std::function<void(PassBuilder&)> declare) : declare_(std::move(declare)) {}
  Status setup(PassBuilder& b) override {
    declare_(b);
    return {};
  }
  void record(const PassContext&) const override {}

 private:
  std::function<void(PassBuilder&)> declare_;
};

/// Declarations only: the device and the cache are never used by them.
struct Builder {
  Device dev;
  PipelineCache pipes;
  PassBuilder b{dev, pipes};

  Result<PassList> setUp(std::vector<std::function<void(PassBuilder&)>> declarations) {
    std::vector<std::unique_ptr<Pass>> passes;
    for (auto& d : declarations) passes.push_back(std::make_unique<DeclaringPass>(std::move(d)));
    return setupPasses(std::move(passes), b);
  }
};

FrameBufferDesc floats(const char* name) { return {sizeof(float), 4, name, {}, {}}; }

const VkImage kFakeImage = reinterpret_cast<VkImage>(std::uintptr_t(0x1000));

TEST(PassDecls, TheFrameSetLayoutHasExactlyTheDeclaredBindings) {
  Builder t;
  t.b.bindsBuffer(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT, floats("table"));
  ASSERT_TRUE(t.setUp({[](PassBuilder& b) {
                         b.name("lit");
                         b.bindsImage(9, VK_SHADER_STAGE_FRAGMENT_BIT, [] { return VkDescriptorImageInfo{}; });
                         b.bindsBuffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                       VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, floats("u"));
                       }}));
  const FrameDecls& decls = t.b.frameDecls();
  ASSERT_EQ(decls.buffers.size(), 2u) << "an image binding has no per-frame buffer";
  EXPECT_EQ(decls.bindings[0].pass, "frame") << "declared before any pass: the recorder core's";
  EXPECT_EQ(decls.bindings[1].pass, "lit");
  auto layout = deriveFrameSetLayout(decls.bindings);
  ASSERT_TRUE(layout) << layout.error().message;
  ASSERT_EQ(layout->size(), 3u);
  const std::uint32_t numbers[] = {0, 3, 9};  // by binding, whatever the order they were declared in
  const VkDescriptorType types[] = {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER};
  const VkShaderStageFlags stages[] = {VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                                       VK_SHADER_STAGE_VERTEX_BIT, VK_SHADER_STAGE_FRAGMENT_BIT};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*layout)[i].binding, numbers[i]);
    EXPECT_EQ((*layout)[i].descriptorType, types[i]);
    EXPECT_EQ((*layout)[i].stageFlags, stages[i]);
    EXPECT_EQ((*layout)[i].descriptorCount, 1u);
  }
}

TEST(PassDecls, ABindingDeclaredTwiceWithDifferentTypesNamesBothPasses) {
  Builder t;
  ASSERT_TRUE(t.setUp({[](PassBuilder& b) {
                         b.name("depth");
                         b.bindsBuffer(4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT, floats("a"));
                       },
                       [](PassBuilder& b) {
                         b.name("lit");
                         b.bindsImage(4, VK_SHADER_STAGE_FRAGMENT_BIT, [] { return VkDescriptorImageInfo{}; });
                       }}));
  auto layout = deriveFrameSetLayout(t.b.frameDecls().bindings);
  ASSERT_FALSE(layout);
  const std::string& m = layout.error().message;
  EXPECT_TRUE(contains(m, "binding 4")) << m;
  EXPECT_TRUE(contains(m, "'depth'")) << m;
  EXPECT_TRUE(contains(m, "'lit'")) << m;
  EXPECT_TRUE(contains(m, "storage buffer")) << m;
  EXPECT_TRUE(contains(m, "image sampler")) << m;
}

TEST(PassDecls, ReadingAnImageNobodyWritesNamesThePassAndTheImage) {
  Builder t;
  auto list = t.setUp({[](PassBuilder& b) {
                         b.name("occluders");
                         b.drawsInto(PassAttachments::own);
                         b.createsImage("depth_map", kFakeImage, {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1},
                                        ImageUse::depth_attachment);
                       },
                       [](PassBuilder& b) {
                         b.name("lit");
                         b.reads("depth_map");
                         b.reads("ao_map");
                       }});
  ASSERT_FALSE(list);
  const std::string& m = list.error().message;
  EXPECT_TRUE(contains(m, "'lit'")) << m;
  EXPECT_TRUE(contains(m, "'ao_map'")) << m;
  EXPECT_FALSE(contains(m, "'depth_map'")) << "the image an earlier pass creates is readable: " << m;
}

/// A depth image made by pass 0 ("depth", own attachments), read by the passes after it in `stages`.
Result<PassList> depthAndReaders(Builder& t, std::vector<VkPipelineStageFlags> stages) {
  std::vector<std::function<void(PassBuilder&)>> decls = {[](PassBuilder& b) {
    b.name("depth");
    b.drawsInto(PassAttachments::own);
    b.createsImage("depth_map", kFakeImage, {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1}, ImageUse::depth_attachment);
  }};
  for (VkPipelineStageFlags s : stages)
    decls.push_back([s](PassBuilder& b) {
      b.name("reader");
      b.reads("depth_map", s);
    });
  return t.setUp(std::move(decls));
}

TEST(PassDecls, AWrittenImageIsTransitionedToWhereItsReadersSampleIt) {
  Builder t;
  auto list = depthAndReaders(t, {VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_PIPELINE_STAGE_VERTEX_SHADER_BIT});
  ASSERT_TRUE(list) << list.error().message;
  const PassTransitions& tr = list->transitions;
  ASSERT_EQ(tr.before.size(), 3u);
  ASSERT_EQ(tr.before[0].size(), 1u);
  ASSERT_EQ(tr.after[0].size(), 1u);
  EXPECT_TRUE(tr.before[1].empty() && tr.after[1].empty() && tr.before[2].empty()) << "readers record no barriers";
  const LayoutChange& in = tr.before[0][0].change;
  const LayoutChange& out = tr.after[0][0].change;
  EXPECT_EQ(tr.after[0][0].image, kFakeImage);
  EXPECT_EQ(out.from, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(out.to, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  EXPECT_EQ(out.src_access, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  EXPECT_EQ(out.dst_access, VkAccessFlags(VK_ACCESS_SHADER_READ_BIT));
  EXPECT_EQ(out.dst_stage, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT)
      << "the transition waits for every reader's stages";
  EXPECT_EQ(in.from, out.to) << "the next frame's writes start from where the readers left it";
  EXPECT_EQ(in.to, out.from);
  EXPECT_EQ(in.src_stage, out.dst_stage);
  ASSERT_EQ(tr.initial.size(), 1u);
  EXPECT_EQ(tr.initial[0].change.from, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(tr.initial[0].change.to, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL) << "before the first frame, as read";
}

TEST(PassDecls, AnImageNobodyReadsStaysAsWritten) {
  Builder t;
  auto list = depthAndReaders(t, {});
  ASSERT_TRUE(list) << list.error().message;
  EXPECT_TRUE(list->transitions.after[0].empty());
  ASSERT_EQ(list->transitions.before[0].size(), 1u);
  EXPECT_EQ(list->transitions.before[0][0].change.from, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
  EXPECT_EQ(list->transitions.initial[0].change.to, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL);
}

TEST(PassDecls, AnImageMadeInsideTheTargetsRenderPassIsRefused) {
  Builder t;
  auto list = t.setUp({[](PassBuilder& b) {
    b.name("inline");
    b.createsImage("mask", kFakeImage, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1}, ImageUse::color_attachment);
  }});
  ASSERT_FALSE(list);
  EXPECT_TRUE(contains(list.error().message, "'inline'")) << list.error().message;
  EXPECT_TRUE(contains(list.error().message, "'mask'")) << list.error().message;
}

}  // namespace
}  // namespace ossa::gpu
