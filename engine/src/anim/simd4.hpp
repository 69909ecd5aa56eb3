#pragma once
// F4: four floats, one SSE2 register on x86-64 (its baseline: no -march
// needed), a plain array elsewhere (or with -DOSSA_F4_SCALAR, which the
// scalar build of the tests uses). Only the operations the animation jobs use.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "ossa/anim/interpolate.hpp"
#include "ossa/core/math.hpp"

#if !defined(OSSA_F4_SCALAR) && (defined(__SSE2__) || defined(_M_X64))
#include <emmintrin.h>
#define OSSA_F4_SSE2 1
#endif

namespace ossa::anim::simd {

/// Inlines a helper whose F4 arrays must stay in registers (GCC keeps an out-of-line
/// call's arrays in memory; the per-joint kernels are a few of these calls in a loop).
#if defined(__GNUC__)
#define OSSA_F4_INLINE [[gnu::always_inline]] inline
#else
#define OSSA_F4_INLINE inline
#endif

/// Unrolls the loop that follows over an F4 array's components, whole, so the array can
/// live in registers (GCC at -O2 keeps a loop over ten F4 rolled, the array in memory).
#if defined(__GNUC__)
#define OSSA_F4_UNROLL _Pragma("GCC unroll 10")
#else
#define OSSA_F4_UNROLL
#endif

#if OSSA_F4_SSE2

struct F4 {
  __m128 v;
};
inline F4 splat(float x) { return {_mm_set1_ps(x)}; }
inline F4 load(const float* p) { return {_mm_loadu_ps(p)}; }
/// Lanes a, b, c, d from four floats (in registers: no load that spans several stores).
inline F4 set(float a, float b, float c, float d) { return {_mm_setr_ps(a, b, c, d)}; }
inline void store(float* p, F4 a) { _mm_storeu_ps(p, a.v); }
/// Four uint16 (8 bytes, any alignment) as floats.
inline F4 loadU16(const std::uint16_t* p) {
  const __m128i w = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
  return {_mm_cvtepi32_ps(_mm_unpacklo_epi16(w, _mm_setzero_si128()))};
}
inline F4 operator+(F4 a, F4 b) { return {_mm_add_ps(a.v, b.v)}; }
inline F4 operator-(F4 a, F4 b) { return {_mm_sub_ps(a.v, b.v)}; }
inline F4 operator*(F4 a, F4 b) { return {_mm_mul_ps(a.v, b.v)}; }
inline F4 operator/(F4 a, F4 b) { return {_mm_div_ps(a.v, b.v)}; }
inline F4 sqrt(F4 a) { return {_mm_sqrt_ps(a.v)}; }
/// Bit i set when lane i of a < b.
inline int lessMask(F4 a, F4 b) { return _mm_movemask_ps(_mm_cmplt_ps(a.v, b.v)); }
inline F4 min(F4 a, F4 b) { return {_mm_min_ps(a.v, b.v)}; }
/// v with its sign flipped in the lanes where s has its sign bit set.
inline F4 flipSign(F4 v, F4 s) { return {_mm_xor_ps(v.v, _mm_and_ps(s.v, _mm_set1_ps(-0.0f)))}; }
/// Lanes 0 and 1 to p[0], p[1].
inline void storeLow2(float* p, F4 a) { _mm_storel_pi(reinterpret_cast<__m64*>(p), a.v); }
inline F4 max(F4 a, F4 b) { return {_mm_max_ps(a.v, b.v)}; }
/// All bits set in the lanes where a == b (a mask for select()).
inline F4 equalMask(F4 a, F4 b) { return {_mm_cmpeq_ps(a.v, b.v)}; }
/// Bit i set when lane i of the mask m is set.
inline int bits(F4 m) { return _mm_movemask_ps(m.v); }
/// a in the lanes where m is set, else b.
inline F4 select(F4 m, F4 a, F4 b) { return {_mm_or_ps(_mm_and_ps(m.v, a.v), _mm_andnot_ps(m.v, b.v))}; }
/// Rows a, b, c, d become the columns (a 4x4 transpose).
inline void transpose(F4& a, F4& b, F4& c, F4& d) { _MM_TRANSPOSE4_PS(a.v, b.v, c.v, d.v); }
/// All bits set in the lanes whose byte p[lane] is not 0 (a mask for select()).
inline F4 nonZeroU8(const std::uint8_t* p) {
  std::int32_t four;
  std::memcpy(&four, p, sizeof four);
  const __m128i zero = _mm_setzero_si128();
  const __m128i x = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(four), zero), zero);
  return {_mm_castsi128_ps(_mm_xor_si128(_mm_cmpeq_epi32(x, zero), _mm_set1_epi32(-1)))};
}

/// Lane I of a in every lane (a shuffle in registers).
template <int I>
inline F4 lane(F4 a) { return {_mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(I, I, I, I))}; }
/// The cross product of lanes x, y, z (lane 3: a.w b.w - a.w b.w): a * b.yzx - a.yzx * b, seen as yzx.
inline F4 cross3(F4 a, F4 b) {
  const __m128 a1 = _mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(3, 0, 2, 1)), b1 = _mm_shuffle_ps(b.v, b.v, _MM_SHUFFLE(3, 0, 2, 1));
  const __m128 c = _mm_sub_ps(_mm_mul_ps(a.v, b1), _mm_mul_ps(a1, b.v));
  return {_mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 0, 2, 1))};
}

/// 1 / sqrt(x) for x > 0: the SSE estimate refined by one Newton step, r (1.5 - x r^2 / 2)
/// (relative error about 2e-7; the estimate differs between CPU makers, so not bit for bit
/// the same everywhere). Elsewhere 1 / std::sqrt(x).
inline float invSqrt(float x) {
  const float r = _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x)));
  return r * (1.5f - 0.5f * x * r * r);
}
inline F4 invSqrt(F4 x) {
  const __m128 r = _mm_rsqrt_ps(x.v);
  return {_mm_mul_ps(r, _mm_sub_ps(_mm_set1_ps(1.5f), _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(0.5f), x.v), _mm_mul_ps(r, r))))};
}
/// 1 / x for x > 0: the SSE estimate refined by one Newton step, r (2 - x r) (relative error
/// about 1e-7, no divider: a fraction of a division's latency and throughput; as invSqrt,
/// not bit for bit the same on every CPU maker). Elsewhere 1 / x.
inline F4 rcp(F4 x) {
  const __m128 r = _mm_rcp_ps(x.v);
  return {_mm_mul_ps(r, _mm_sub_ps(_mm_set1_ps(2.0f), _mm_mul_ps(x.v, r)))};
}

#else

struct F4 {
  float v[4];
};
inline F4 splat(float x) { return {{x, x, x, x}}; }
inline F4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
inline F4 set(float a, float b, float c, float d) { return {{a, b, c, d}}; }
inline void store(float* p, F4 a) { for (int i = 0; i < 4; ++i) p[i] = a.v[i]; }
inline F4 loadU16(const std::uint16_t* p) { return {{float(p[0]), float(p[1]), float(p[2]), float(p[3])}}; }
#define OSSA_F4_OP(op)                                  \
  inline F4 operator op(F4 a, F4 b) {                   \
    F4 r;                                               \
    for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] op b.v[i]; \
    return r;                                           \
  }
OSSA_F4_OP(+)
OSSA_F4_OP(-)
OSSA_F4_OP(*)
OSSA_F4_OP(/)
#undef OSSA_F4_OP
inline F4 sqrt(F4 a) { return {{std::sqrt(a.v[0]), std::sqrt(a.v[1]), std::sqrt(a.v[2]), std::sqrt(a.v[3])}}; }
inline int lessMask(F4 a, F4 b) {
  int m = 0;
  for (int i = 0; i < 4; ++i) m |= (a.v[i] < b.v[i] ? 1 : 0) << i;
  return m;
}
inline F4 min(F4 a, F4 b) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = b.v[i] < a.v[i] ? b.v[i] : a.v[i];
  return r;
}
inline F4 flipSign(F4 v, F4 s) {
  for (int i = 0; i < 4; ++i) v.v[i] = std::signbit(s.v[i]) ? -v.v[i] : v.v[i];
  return v;
}
inline void storeLow2(float* p, F4 a) { p[0] = a.v[0]; p[1] = a.v[1]; }
inline F4 max(F4 a, F4 b) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] < b.v[i] ? b.v[i] : a.v[i];
  return r;
}
inline F4 equalMask(F4 a, F4 b) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] == b.v[i] ? -1.0f : 0.0f;  // only the sign is read
  return r;
}
inline int bits(F4 m) {
  int r = 0;
  for (int i = 0; i < 4; ++i) r |= (std::signbit(m.v[i]) ? 1 : 0) << i;
  return r;
}
inline F4 select(F4 m, F4 a, F4 b) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = std::signbit(m.v[i]) ? a.v[i] : b.v[i];
  return r;
}
inline F4 nonZeroU8(const std::uint8_t* p) {
  F4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = p[i] ? -1.0f : 0.0f;  // only the sign is read
  return r;
}
template <int I>
inline F4 lane(F4 a) { return splat(a.v[I]); }
inline F4 cross3(F4 a, F4 b) {
  const float* x = a.v;
  const float* y = b.v;
  return {{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0], x[3] * y[3] - x[3] * y[3]}};
}
inline float invSqrt(float x) { return 1.0f / std::sqrt(x); }
inline F4 invSqrt(F4 x) { return splat(1.0f) / sqrt(x); }
inline F4 rcp(F4 x) { return splat(1.0f) / x; }
inline void transpose(F4& a, F4& b, F4& c, F4& d) {
  F4* r[4] = {&a, &b, &c, &d};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const float t = r[i]->v[j];
      r[i]->v[j] = r[j]->v[i];
      r[j]->v[i] = t;
    }
}

#endif

// --- Trs <-> lanes. A Trs is 10 consecutive floats: T xyz, R xyzw (glm's quat storage), S xyz.
static_assert(sizeof(Trs) == 10 * sizeof(float) && offsetof(Trs, rotation) == 3 * sizeof(float) &&
              offsetof(Trs, scale) == 7 * sizeof(float) && offsetof(quat, x) == 0 && offsetof(quat, w) == 12);

/// Components (T xyz, R xyzw, S xyz) of four consecutive Trs, one F4 each
/// with lane j = src[j]: three loads per joint and three transposes.
OSSA_F4_INLINE void loadTrs4(const Trs* src, F4 (&c)[10]) {
  const float* f = reinterpret_cast<const float*>(src);
  F4 a[4], b[4], d[4];
  for (int j = 0; j < 4; ++j) {
    a[j] = load(f + 10 * j);      // t.xyz, q.x
    b[j] = load(f + 10 * j + 4);  // q.yzw, s.x
    d[j] = load(f + 10 * j + 6);  // q.w, s.xyz
  }
  transpose(a[0], a[1], a[2], a[3]);
  transpose(b[0], b[1], b[2], b[3]);
  transpose(d[0], d[1], d[2], d[3]);
  c[0] = a[0], c[1] = a[1], c[2] = a[2], c[3] = a[3];
  c[4] = b[0], c[5] = b[1], c[6] = b[2], c[7] = b[3];
  c[8] = d[2], c[9] = d[3];
}

/// The inverse: lane j of the components to *dst[j] (skipped when null).
OSSA_F4_INLINE void storeTrs4(F4 (&c)[10], Trs* const (&dst)[4]) {
  F4 spare0 = c[9], spare1 = c[9];
  transpose(c[0], c[1], c[2], c[3]);
  transpose(c[4], c[5], c[6], c[7]);
  transpose(c[8], c[9], spare0, spare1);
  const F4 third[4] = {c[8], c[9], spare0, spare1};
  for (int j = 0; j < 4; ++j) {
    if (!dst[j]) continue;
    float* o = reinterpret_cast<float*>(dst[j]);
    store(o, c[j]);
    store(o + 4, c[4 + j]);
    storeLow2(o + 8, third[j]);
  }
}

/// Eberly's polynomial slerp ("A Fast and Accurate Algorithm for Computing
/// SLERP", 2011), the same 8-term form and operations as anim::slerp(), split
/// in two: SlerpPoly holds what depends on t only (one per sampling or blend
/// call: every joint shares t), slerpWeights() the per-lane rest.
struct SlerpPoly {
  F4 t, d;          ///< t and 1 - t
  F4 pt[8], pd[8];  ///< u[i] t^2 - v[i] and u[i] (1 - t)^2 - v[i]
  /// Every lane at tt: the terms computed once in scalar floats.
  explicit SlerpPoly(float tt) {
    const float dd = 1.0f - tt;
    const float t2 = tt * tt, d2 = dd * dd;
    t = splat(tt);
    d = splat(dd);
    for (int i = 0; i < 8; ++i) {
      pt[i] = splat(kU[i] * t2 - kV[i]);
      pd[i] = splat(kU[i] * d2 - kV[i]);
    }
  }
  /// A t of its own per lane: the same operations lane by lane, so the same floats.
  explicit SlerpPoly(F4 tt) {
    t = tt;
    d = splat(1.0f) - tt;
    const F4 t2 = t * t, d2 = d * d;
    for (int i = 0; i < 8; ++i) {
      pt[i] = splat(kU[i]) * t2 - splat(kV[i]);
      pd[i] = splat(kU[i]) * d2 - splat(kV[i]);
    }
  }

 private:
  static constexpr float kOnePlusMu = 1.90110745351730037f;
  static constexpr float kU[8] = {1.0f / (1 * 3), 1.0f / (2 * 5), 1.0f / (3 * 7), 1.0f / (4 * 9),
                                  1.0f / (5 * 11), 1.0f / (6 * 13), 1.0f / (7 * 15), kOnePlusMu / (8 * 17)};
  static constexpr float kV[8] = {1.0f / 3, 2.0f / 5, 3.0f / 7, 4.0f / 9,
                                  5.0f / 11, 6.0f / 13, 7.0f / 15, kOnePlusMu * 8 / 17};
};

/// For x = dot(a, b) >= 0.5 (within 120 degrees): the weights of a (cd) and
/// b (ct). The caller normalizes a * cd + b * ct.
OSSA_F4_INLINE void slerpWeights(F4 x, const SlerpPoly& p, F4& cd, F4& ct) {
  const F4 one = splat(1.0f);
  const F4 xm1 = x - one;
  ct = one;
  cd = one;
  for (int i = 7; i >= 0; --i) {  // Horner, as slerp(): 1 + (u t^2 - v) (x - 1) c
    ct = one + p.pt[i] * xm1 * ct;
    cd = one + p.pd[i] * xm1 * cd;
  }
  ct = ct * p.t;
  cd = cd * p.d;
}

// glm::dot of two quaternions (components x y z w), lane by lane in glm's order: (w + x) + (y + z).
inline F4 dot4(const F4* a, const F4* b) { return (a[3] * b[3] + a[0] * b[0]) + (a[1] * b[1] + a[2] * b[2]); }

/// The lanes set in `far` (a lessMask() result) of out[0..4) = slerp(qa, qb, t) redone by
/// the scalar slerp() (its trigonometric branch, for rotations over 120 degrees apart).
inline void redoFarLanes(const F4* qa, const F4* qb, F4 t, int far, F4* out) {
  if (far == 0) return;
  alignas(16) float la[4][4], lb[4][4], lo[4][4], lt[4];
  for (int i = 0; i < 4; ++i) {
    store(la[i], qa[i]);
    store(lb[i], qb[i]);
    store(lo[i], out[i]);
  }
  store(lt, t);
  for (int l = 0; l < 4; ++l) {
    if (!(far & (1 << l))) continue;
    const quat q = slerp(quat(la[3][l], la[0][l], la[1][l], la[2][l]), quat(lb[3][l], lb[0][l], lb[1][l], lb[2][l]), lt[l]);
    lo[0][l] = q.x;
    lo[1][l] = q.y;
    lo[2][l] = q.z;
    lo[3][l] = q.w;
  }
  for (int i = 0; i < 4; ++i) out[i] = load(lo[i]);
}

/// slerp() of four rotations qa -> qb (x y z w, one F4 each) at poly.t, lane by lane in the
/// same operations as its polynomial branch, on the shortest arc; lanes over 120 degrees
/// apart (its trigonometric branch) go through slerp() itself. Writes out[0..4).
OSSA_F4_INLINE void slerp4(const F4* qa, const F4* qb0, const SlerpPoly& poly, F4* out) {
  F4 qb[4];
  const F4 x0 = dot4(qa, qb0);
  for (int i = 0; i < 4; ++i) qb[i] = flipSign(qb0[i], x0);  // shortest arc
  const F4 x = min(flipSign(x0, x0), splat(1.0f));
  F4 cd, ct;
  slerpWeights(x, poly, cd, ct);
  F4 r[4];
  for (int i = 0; i < 4; ++i) r[i] = qa[i] * cd + qb[i] * ct;
  const F4 inv = splat(1.0f) / sqrt(dot4(r, r));
  for (int i = 0; i < 4; ++i) out[i] = r[i] * inv;
  redoFarLanes(qa, qb0, poly.t, lessMask(x, splat(0.5f)), out);
}

}  // namespace ossa::anim::simd
