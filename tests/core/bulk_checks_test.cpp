// firstNonFinite / firstNotBelow: the first bad value wherever it sits (in a
// vector lane, in the scalar tail, across block edges), and none when none is.
#include "ossa/core/bulk_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace ossa {
namespace {

TEST(BulkChecks, FirstNonFiniteFindsTheFirstNanOrInfinityAnywhere) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1e30f, 1e30f);
  for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 1023u, 1024u, 1025u, 5000u}) {
    std::vector<float> v(n);
    for (float& x : v) x = u(rng);
    if (n) v[n / 2] = std::numeric_limits<float>::max();  // the largest finite value is finite
    ASSERT_EQ(firstNonFinite(v.data(), n), n) << n;
    for (float bad : {std::nanf(""), -std::nanf(""), std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()}) {
      for (std::size_t at : {std::size_t(0), n / 3, n ? n - 1 : 0}) {
        if (at >= n) continue;
        std::vector<float> w = v;
        w[at] = bad;
        if (at + 7 < n) w[at + 7] = bad;  // a later one does not hide the first
        EXPECT_EQ(firstNonFinite(w.data(), n), at) << "n " << n << " at " << at << " value " << bad;
      }
    }
  }
}

TEST(BulkChecks, FirstNonFiniteSeesEveryPositionOfEveryLength) {
  // Every index of every length up to two blocks and a bit: each of the four
  // 16-float accumulators, the 4-float loop after them, the scalar tail, and the
  // block edge at 1024.
  for (std::size_t n = 1; n <= 2100; n += (n < 80 ? 1 : 97)) {
    std::vector<float> v(n, 1.5f);
    for (std::size_t at = 0; at < n; ++at) {
      v[at] = std::numeric_limits<float>::infinity();
      ASSERT_EQ(firstNonFinite(v.data(), n), at) << "n " << n;
      v[at] = 1.5f;
    }
    ASSERT_EQ(firstNonFinite(v.data(), n), n);
  }
}

TEST(BulkChecks, FirstNotIncreasingFindsEveryStallRepeatAndNan) {
  for (std::size_t n : {0u, 1u, 2u, 3u, 8u, 9u, 17u, 1023u, 1024u, 1025u, 1026u, 2049u, 3000u}) {
    std::vector<float> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<float>(i) * 0.5f - 100.0f;
    ASSERT_EQ(firstNotIncreasing(v.data(), n), n) << n;
    for (std::size_t at = 1; at < n; ++at) {  // every position: both accumulators, the tail, across block edges
      const float keep = v[at];
      for (float bad : {v[at - 1], v[at - 1] - 1.0f, std::nanf("")}) {
        v[at] = bad;
        ASSERT_EQ(firstNotIncreasing(v.data(), n), at) << "n " << n << " at " << at << " value " << bad;
      }
      v[at] = keep;
    }
  }
  const float nan_first[] = {std::nanf(""), 1.0f, 2.0f};
  EXPECT_EQ(firstNotIncreasing(nan_first, 3), 1u);  // 1 > NaN is false
}

TEST(BulkChecks, FirstNotBelowComparesUnsigned) {
  for (std::size_t n : {1u, 4u, 7u, 1024u, 1031u, 3000u}) {
    std::vector<std::uint32_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint32_t>(i % 100);
    EXPECT_EQ(firstNotBelow(v.data(), n, 100), n);
    EXPECT_EQ(firstNotBelow(v.data(), n, 0), 0u) << "nothing is below 0";
    for (std::size_t at : {std::size_t(0), n / 2, n - 1}) {
      std::vector<std::uint32_t> w = v;
      w[at] = 0x80000000u;  // above INT32_MAX: a signed compare would call it negative
      EXPECT_EQ(firstNotBelow(w.data(), n, 100), at) << n;
      w[at] = 100;  // exactly the limit
      EXPECT_EQ(firstNotBelow(w.data(), n, 100), at) << n;
      w[at] = UINT32_MAX;
      EXPECT_EQ(firstNotBelow(w.data(), n, UINT32_MAX), at) << n;
      EXPECT_EQ(firstNotBelow(v.data(), n, UINT32_MAX), n);
    }
  }
  EXPECT_EQ(firstNotBelow(nullptr, 0, 5), 0u);
}

}  // namespace
}  // namespace ossa
