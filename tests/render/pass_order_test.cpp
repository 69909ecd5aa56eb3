// checkPassOrder (engine/src/gpu/pass.hpp) on the passes' declarations: a pass may read
// frame data, or what an earlier pass creates or writes; anything else is an error
// that names the pass, what it reads, and the pass that makes it too late.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gpu/pass.hpp"

namespace ossa::gpu {
namespace {

PassDecl decl(const char* name, std::vector<std::string> reads, std::vector<std::string> creates = {},
              std::vector<std::string> writes = {}) {
  PassDecl d;
  d.name = name;
  d.reads = std::move(reads);
  d.creates = std::move(creates);
  d.writes = std::move(writes);
  return d;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(PassOrder, FrameDataAndEarlierPassesOutputsMayBeRead) {
  const std::vector<PassDecl> passes = {decl("depth", {kFrameDraws, kFramePalettes}, {"depth_map"}),
                                        decl("lit", {kFrameDraws, "depth_map"}), decl("post", {"lit_colour"}, {}, {})};
  EXPECT_TRUE(checkPassOrder(std::span(passes).first(2)).ok());
  EXPECT_FALSE(checkPassOrder(passes).ok()) << "nothing writes lit_colour yet";
  std::vector<PassDecl> written = passes;
  written[1].writes = {"lit_colour"};
  EXPECT_TRUE(checkPassOrder(written).ok()) << "a written buffer is readable after its writer";
}

TEST(PassOrder, ReadingWhatNoPassMakesNamesThePassAndTheImage) {
  const std::vector<PassDecl> passes = {decl("scene", {kFrameDraws, "shadow_map"}), decl("skeleton", {kFrameLines})};
  const Status st = checkPassOrder(passes);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.error().message, "'scene'")) << st.error().message;
  EXPECT_TRUE(contains(st.error().message, "'shadow_map'")) << st.error().message;
  EXPECT_TRUE(contains(st.error().message, "no pass")) << st.error().message;
}

TEST(PassOrder, ReadingBeforeTheWriterNamesBothPasses) {
  const std::vector<PassDecl> passes = {decl("ground", {"shadow_map"}), decl("shadow", {kFrameDraws}, {"shadow_map"})};
  const Status st = checkPassOrder(passes);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.error().message, "'ground'")) << st.error().message;
  EXPECT_TRUE(contains(st.error().message, "'shadow_map'")) << st.error().message;
  EXPECT_TRUE(contains(st.error().message, "'shadow'")) << st.error().message;
  std::vector<PassDecl> fixed = {passes[1], passes[0]};
  EXPECT_TRUE(checkPassOrder(fixed).ok());
}

TEST(PassOrder, APassDoesNotFeedItself) {
  const std::vector<PassDecl> passes = {decl("loop", {"history"}, {}, {"history"})};
  const Status st = checkPassOrder(passes);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.error().message, "'loop'")) << st.error().message;
}

}  // namespace
}  // namespace ossa::gpu
