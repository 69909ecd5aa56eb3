#pragma once
// Shared helpers for tests that render: a Gpu with validation required, a
// skip only when no Vulkan device exists at all, and image dumps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "ossa/assets/image_io.hpp"
#include "ossa/gpu/gpu.hpp"

namespace ossa::test {

inline std::filesystem::path outDir() {
  const char* env = std::getenv("OSSA_TEST_OUT");
  std::filesystem::path p = env ? env : "test_out";
  std::filesystem::create_directories(p);
  return p;
}

/// Writes `img` as OUT/name.png and returns the path.
inline std::filesystem::path dump(const gpu::ImageRgba8& img, const std::string& name) {
  auto p = outDir() / (name + ".png");
  (void)writePng(p, img.width, img.height, img.pixels);
  return p;
}

/// A Gpu for the test, or nullptr after GTEST_SKIP when no Vulkan device exists.
/// The validation layer is required (CI installs it).
inline std::unique_ptr<gpu::Gpu> makeGpu() {
  if (!gpu::Gpu::available()) return nullptr;
  gpu::GpuOptions o;
  o.require_validation = std::getenv("OSSA_NO_VALIDATION") == nullptr;
  auto g = gpu::Gpu::create(o);
  if (!g) {
    ADD_FAILURE() << "Gpu::create failed: " << g.error().str();
    return nullptr;
  }
  return std::move(*g);
}

#define OSSA_REQUIRE_GPU(var)                                              \
  auto var = ::ossa::test::makeGpu();                                      \
  if (!var) {                                                              \
    if (!::ossa::gpu::Gpu::available()) GTEST_SKIP() << "no Vulkan device on this machine"; \
    return;                                                                \
  }

/// The sRGB encoding of a linear colour component: what an sRGB target stores for it.
inline float toSrgb(float c) {
  c = c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}
/// The linear value of an sRGB-encoded component.
inline float fromSrgb(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
/// A linear colour as the (sRGB) targets display it; alpha unchanged.
inline vec4 displayed(vec4 linear) { return {toSrgb(linear.r), toSrgb(linear.g), toSrgb(linear.b), linear.a}; }
inline vec3 displayed(vec3 linear) { return {toSrgb(linear.r), toSrgb(linear.g), toSrgb(linear.b)}; }

inline void expectNoValidationMessages(const gpu::Gpu& g) {
  auto s = g.validationStats();
  EXPECT_EQ(s.errors, 0u);
  EXPECT_EQ(s.warnings, 0u);
  for (const auto& m : s.messages) ADD_FAILURE() << "validation: " << m;
}

}  // namespace ossa::test
