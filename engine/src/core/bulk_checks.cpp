#include "ossa/core/bulk_checks.hpp"

#include <algorithm>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ossa {

namespace {

constexpr std::size_t kBlock = 1024;
constexpr std::uint32_t kExponent = 0x7f800000u;  // all ones: NaN or infinity

// -O2 does not vectorise these loops (GCC 12), so SSE2, which every x86-64 has,
// is spelled out; other targets take the plain loops.

/// True when some float of the block is NaN or infinite.
bool blockHasNonFinite(const float* v, std::size_t n) {
  std::size_t i = 0;
  std::uint32_t bad = 0;
#if defined(__SSE2__)
  const __m128i exponent = _mm_set1_epi32(static_cast<int>(kExponent));
  const auto nonFinite = [&](std::size_t at) {
    const __m128i bits = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v + at));
    return _mm_cmpeq_epi32(_mm_and_si128(bits, exponent), exponent);
  };
  // Four independent accumulators: one OR chain would hold the loop to 4 floats a cycle.
  __m128i a0 = _mm_setzero_si128(), a1 = a0, a2 = a0, a3 = a0;
  for (; i + 16 <= n; i += 16) {
    a0 = _mm_or_si128(a0, nonFinite(i));
    a1 = _mm_or_si128(a1, nonFinite(i + 4));
    a2 = _mm_or_si128(a2, nonFinite(i + 8));
    a3 = _mm_or_si128(a3, nonFinite(i + 12));
  }
  for (; i + 4 <= n; i += 4) a0 = _mm_or_si128(a0, nonFinite(i));
  bad = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_or_si128(_mm_or_si128(a0, a1), _mm_or_si128(a2, a3))));
#endif
  for (; i < n; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, v + i, sizeof bits);
    bad |= static_cast<std::uint32_t>((bits & kExponent) == kExponent);
  }
  return bad != 0;
}

/// True when some value of the block is `limit` or more.
bool blockReaches(const std::uint32_t* v, std::size_t n, std::uint32_t limit) {
  if (limit == 0) return n > 0;
  std::size_t i = 0;
  std::uint32_t hit = 0;
#if defined(__SSE2__)
  // Unsigned v >= limit is signed (v ^ 2^31) > ((limit - 1) ^ 2^31).
  const __m128i flip = _mm_set1_epi32(static_cast<int>(0x80000000u));
  const __m128i below = _mm_set1_epi32(static_cast<int>((limit - 1) ^ 0x80000000u));
  __m128i any = _mm_setzero_si128();
  for (; i + 4 <= n; i += 4) {
    const __m128i x = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v + i)), flip);
    any = _mm_or_si128(any, _mm_cmpgt_epi32(x, below));
  }
  hit = static_cast<std::uint32_t>(_mm_movemask_epi8(any));
#endif
  for (; i < n; ++i) hit |= static_cast<std::uint32_t>(v[i] >= limit);
  return hit != 0;
}

/// True when some value of the block (v[0] compared with v[-1] too, when `from`
/// is 1) is not greater than the one before it.
bool blockStalls(const float* v, std::size_t from, std::size_t n) {
  std::size_t i = from;
  bool stall = false;
#if defined(__SSE2__)
  __m128 a0 = _mm_setzero_ps(), a1 = a0;  // not-greater lanes, all ones
  for (; i + 8 <= n; i += 8) {
    a0 = _mm_or_ps(a0, _mm_cmpngt_ps(_mm_loadu_ps(v + i), _mm_loadu_ps(v + i - 1)));
    a1 = _mm_or_ps(a1, _mm_cmpngt_ps(_mm_loadu_ps(v + i + 4), _mm_loadu_ps(v + i + 3)));
  }
  stall = _mm_movemask_ps(_mm_or_ps(a0, a1)) != 0;
#endif
  for (; i < n; ++i) stall |= !(v[i] > v[i - 1]);
  return stall;
}

}  // namespace

std::size_t firstNotIncreasing(const float* values, std::size_t n) noexcept {
  for (std::size_t at = 0; at < n; at += kBlock) {
    const std::size_t len = std::min(kBlock, n - at);
    const std::size_t from = at == 0 ? 1 : 0;  // values[at] is compared with values[at - 1]
    if (len <= from || !blockStalls(values + at, from, len)) continue;
    for (std::size_t i = at + from; i < at + len; ++i)
      if (!(values[i] > values[i - 1])) return i;
  }
  return n;
}

std::size_t firstNonFinite(const float* values, std::size_t n) noexcept {
  for (std::size_t at = 0; at < n; at += kBlock) {
    const std::size_t len = std::min(kBlock, n - at);
    if (!blockHasNonFinite(values + at, len)) continue;
    for (std::size_t i = at; i < at + len; ++i)
      if (!(values[i] - values[i] == 0.0f)) return i;  // inf - inf and NaN - NaN are NaN
  }
  return n;
}

std::size_t firstNotBelow(const std::uint32_t* values, std::size_t n, std::uint32_t limit) noexcept {
  for (std::size_t at = 0; at < n; at += kBlock) {
    const std::size_t len = std::min(kBlock, n - at);
    if (!blockReaches(values + at, len, limit)) continue;
    for (std::size_t i = at; i < at + len; ++i)
      if (values[i] >= limit) return i;
  }
  return n;
}

}  // namespace ossa
