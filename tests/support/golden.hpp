#pragma once
// Golden images: a rendered frame against tests/render/golden/NAME.png with a
// tolerance for driver and rounding noise. OSSA_UPDATE_GOLDENS=1 rewrites the
// goldens; a failure writes the actual frame and the diff next to the test log.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "ossa/assets/image_io.hpp"
#include "ossa/gpu/gpu.hpp"
#include "support/gpu_fixture.hpp"

namespace ossa::test {

/// Writes actual and diff PNGs next to the test log and fails with their paths when
/// `actual` is not within tolerance of the golden `name`.
inline void compareWithGolden(const gpu::ImageRgba8& actual, const std::string& name) {
  const std::filesystem::path golden = std::filesystem::path(OSSA_SOURCE_DIR) / "tests/render/golden" / (name + ".png");
  if (const char* u = std::getenv("OSSA_UPDATE_GOLDENS"); u && *u == '1') {
    ASSERT_TRUE(writePng(golden, actual.width, actual.height, actual.pixels).ok());
    return;
  }
  auto want = loadImage(golden);
  ASSERT_TRUE(want) << golden << ": " << want.error().str() << " (OSSA_UPDATE_GOLDENS=1 writes it)";
  ASSERT_EQ(want->width, actual.width);
  ASSERT_EQ(want->height, actual.height);
  gpu::ImageRgba8 diff = actual;
  double total = 0;
  std::size_t large = 0;
  for (std::size_t i = 0; i < actual.pixels.size(); i += 4) {
    int worst = 0;
    for (int k = 0; k < 3; ++k) {
      const int d = std::abs(int(actual.pixels[i + k]) - int(want->rgba[i + k]));
      total += d;
      worst = std::max(worst, d);
      diff.pixels[i + k] = std::uint8_t(std::min(255, d * 8));
    }
    diff.pixels[i + 3] = 255;
    large += worst > 40;
  }
  const std::size_t n = actual.pixels.size() / 4;
  const double mean = total / (3.0 * double(n));
  // Tolerance: driver and rounding noise, not a changed picture.
  if (mean > 1.5 || large > n / 200) {
    const auto a = dump(actual, name + ".actual"), d = dump(diff, name + ".diff");
    ADD_FAILURE() << name << " differs from " << golden << ": mean " << mean << " per channel, " << large
                  << " pixels off by > 40\n  actual: " << a << "\n  diff:   " << d;
  }
}

}  // namespace ossa::test
