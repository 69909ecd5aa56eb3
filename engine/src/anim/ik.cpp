#include "ossa/anim/ik.hpp"

#include <algorithm>
#include <cmath>

#include "ossa/anim/interpolate.hpp"
#include "ossa/ecs/world.hpp"
#include "ossa/scene/components.hpp"
#include "compose.hpp"

namespace ossa::anim {
namespace {

constexpr float kEpsilon = 1e-8f;

bool finite(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
/// Every entry finite: x * 0 is 0 for a finite x and NaN otherwise, four entries at a time.
bool finite(const mat4& m) {
  const float* f = &m[0][0];
  const simd::F4 zero = simd::splat(0.0f);
  const simd::F4 z = simd::load(f) * zero + simd::load(f + 4) * zero + simd::load(f + 8) * zero + simd::load(f + 12) * zero;
  return simd::bits(simd::equalMask(z, zero)) == 0xF;
}

vec3 position(const mat4& m) { return vec3(m[3]); }

/// q * s and p * q (glm's products, the same floats), always inlined into the solvers.
OSSA_F4_INLINE quat scaled(const quat& q, float s) { return quat(q.w * s, q.x * s, q.y * s, q.z * s); }
OSSA_F4_INLINE quat product(const quat& p, const quat& q) {
  return quat(p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z, p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
              p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z, p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x);
}

/// `q` (not ~0) normalised.
OSSA_F4_INLINE quat unit(const quat& q) { return scaled(q, simd::invSqrt(glm::dot(q, q))); }

/// The rotation of a model matrix with its scale divided out, as its unit columns: toLocal
/// and fromLocal turn a vector by its inverse and by it, without a quaternion.
struct Frame {
  vec3 x, y, z;
  /// The three column lengths at once (one reciprocal square root of four lanes).
  OSSA_F4_INLINE explicit Frame(const mat4& m) {
    const float* f = &m[0][0];
    simd::F4 c0 = simd::load(f), c1 = simd::load(f + 4), c2 = simd::load(f + 8);
    simd::F4 s0 = c0 * c0, s1 = c1 * c1, s2 = c2 * c2, s3 = simd::splat(0.0f);
    simd::transpose(s0, s1, s2, s3);  // s0 = the columns' x^2, s1 their y^2, s2 their z^2
    const simd::F4 len2 = s0 + s1 + s2, one = simd::splat(1.0f);
    const simd::F4 small = simd::equalMask(simd::min(len2, simd::splat(kEpsilon * kEpsilon)), len2);
    alignas(16) float inv[4];
    simd::store(inv, simd::select(small, one, simd::invSqrt(simd::max(len2, simd::splat(kEpsilon * kEpsilon)))));
    x = vec3(m[0]) * inv[0], y = vec3(m[1]) * inv[1], z = vec3(m[2]) * inv[2];
  }
  OSSA_F4_INLINE vec3 toLocal(const vec3& v) const { return vec3(glm::dot(x, v), glm::dot(y, v), glm::dot(z, v)); }
  OSSA_F4_INLINE vec3 fromLocal(const vec3& v) const { return x * v.x + y * v.y + z * v.z; }
  /// Q^-1 * r * Q for the frame's rotation Q: the same turn about the axis seen locally.
  OSSA_F4_INLINE quat toLocal(const quat& r) const { return unit(seenLocally(r)); }
  /// toLocal() not normalised (for a correction that IkPose::apply normalises with the rotation).
  OSSA_F4_INLINE quat seenLocally(const quat& r) const {
    const vec3 v = toLocal(vec3(r.x, r.y, r.z));
    return quat(r.w, v.x, v.y, v.z);
  }
};

/// The shortest arc from `from` to `to` given `lengths` = |from| |to| (known or ~1 for the
/// solvers' unit and equal-length vectors): (L + f.t, f x t) / sqrt(2 L (L + f.t)), its norm
/// since |f x t|^2 = L^2 - (f.t)^2. shortestArc() when either is ~0 or they are opposite.
/// Its two parts: the quaternion before the normalisation (`raw`; unit for shortestArc()'s
/// cases) and the factor that normalises it, so what reads only a direction turned by the
/// arc need not wait for the reciprocal square root.
struct Arc {
  quat raw;
  float inv = 1.0f;
  quat unit() const { return quat(raw.w * inv, raw.x * inv, raw.y * inv, raw.z * inv); }
};
OSSA_F4_INLINE Arc arcParts(const vec3& from, const vec3& to, float lengths) {
  const float c = glm::dot(from, to);
  if (lengths < kEpsilon * kEpsilon || c < (-1.0f + 1e-6f) * lengths) return {shortestArc(from, to)};
  const vec3 axis = glm::cross(from, to);
  return {quat(lengths + c, axis.x, axis.y, axis.z), simd::invSqrt(2.0f * lengths * (lengths + c))};
}
OSSA_F4_INLINE quat arc(const vec3& from, const vec3& to, float lengths) { return arcParts(from, to, lengths).unit(); }

/// q v q^-1 |q|^2 for any q (not only unit ones): v turned by q and scaled by |q|^2.
OSSA_F4_INLINE vec3 turnScaled(const quat& q, const vec3& v) {
  const vec3 u(q.x, q.y, q.z);
  return (q.w * q.w - glm::dot(u, u)) * v + (2.0f * glm::dot(u, v)) * u + (2.0f * q.w) * glm::cross(u, v);
}

/// simd::slerpWeights(x, SlerpPoly(w)) as lanes (ct, cd, ct, cd): the weights of q and of
/// identity in slerp(identity, q, w) for x = q.w in [0.5, 1]. Its nested series
/// 1 + a0 y (1 + a1 y (1 + ... (1 + a7 y))), y = x - 1, expanded into the powers of y: their
/// coefficients (prefix products of the a_i) depend on w alone, so they are ready before x
/// is, and the polynomial is summed in three levels of y^2, y^4, y^8 instead of eight nested
/// steps. Lanes 0 and 1 are the series at w and at 1 - w (SlerpPoly's pt at 1 - w is its pd at w).
OSSA_F4_INLINE simd::F4 identityWeights(float x, float w) {
  const simd::F4 tt = simd::set(w, 1.0f - w, w, 1.0f - w);
  const simd::SlerpPoly poly(tt);
  simd::F4 p[9];
  p[0] = simd::splat(1.0f);
  for (int i = 0; i < 8; ++i) p[i + 1] = p[i] * poly.pt[i];
  const simd::F4 y = simd::splat(x - 1.0f), y2 = y * y, y4 = y2 * y2;
  const simd::F4 low = (p[0] + p[1] * y) + y2 * (p[2] + p[3] * y);
  const simd::F4 high = (p[4] + p[5] * y) + y2 * (p[6] + p[7] * y);
  return (low + y4 * (high + y4 * p[8])) * tt;
}

/// Unit `q` taken from identity by `w` in [0, 1] along the shortest arc: the same axis, w
/// times the angle, `q` itself at w = 1. slerp(identity, q, w) inlined: within 120 degrees
/// its polynomial weights (simd::slerpWeights, the same operations; identity's zero
/// components left out), beyond them slerp() itself.
OSSA_F4_INLINE quat fromIdentity(quat q, float w) {
  if (w >= 1.0f) return q;
  if (q.w < 0.0f) q = -q;
  if (q.w < 0.5f) return slerp(quat(1.0f, 0.0f, 0.0f, 0.0f), q, w);
  alignas(16) float c[4];
  simd::store(c, identityWeights(std::min(q.w, 1.0f), w));
  const quat r(c[1] + c[0] * q.w, c[0] * q.x, c[0] * q.y, c[0] * q.z);
  return scaled(r, simd::invSqrt(glm::dot(r, r)));
}

/// Unit `r` (w >= 0) cut to a turn of at most `max_angle` about its axis, compared through
/// cosines: the half angle exceeds max/2 when w < cos(max/2); then w = cos(max/2) and the
/// axis part is scaled to sin(max/2) = sqrt(1 - w^2).
OSSA_F4_INLINE quat limited(const quat& r, float max_angle) {
  const float c = std::cos(0.5f * std::min(max_angle, 3.14159265f));
  if (r.w >= c) return r;
  const vec3 v(r.x, r.y, r.z);
  const float len2 = glm::dot(v, v);
  if (len2 < kEpsilon * kEpsilon) return r;
  const vec3 s = v * (std::sqrt(std::max(0.0f, 1.0f - c * c)) * simd::invSqrt(len2));
  return quat(c, s.x, s.y, s.z);
}

/// Some unit vector orthogonal to unit `v`.
vec3 anyPerpendicular(const vec3& v) {
  const vec3 a = std::abs(v.x) < 0.9f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
  return glm::normalize(glm::cross(v, a));
}

/// The unit part of `v` orthogonal to unit `dir`, or zero when there is none (none: below
/// 1e-6 of |v|, or of 1 when |v| is shorter and `floor` is 1).
OSSA_F4_INLINE vec3 orthogonalPart(const vec3& v, const vec3& dir, float floor = 1.0f) {
  const vec3 o = v - glm::dot(v, dir) * dir;
  const float len2 = glm::dot(o, o), scale = std::max(glm::dot(v, v), floor);
  return len2 > 1e-12f * scale ? o * simd::invSqrt(len2) : vec3(0.0f);
}

/// d = |t - s| softened by `soften` over the chain length `reach`.
float softened(float d, float reach, float soften) {
  const float r = d / reach;
  if (soften >= 1.0f || r <= soften) return d;
  return reach * (soften + (1.0f - soften) * (1.0f - std::exp((soften - r) / (1.0f - soften))));
}

/// The plane direction of the bend: the pole (else the middle joint's offset) orthogonal to dir.
OSSA_F4_INLINE vec3 bendDirection(const TwoBoneIKJob& j, const vec3& dir, const vec3& s, const vec3& m) {
  vec3 u = orthogonalPart(j.pole, dir);
  if (u == vec3(0.0f)) u = orthogonalPart(m - s, dir);
  if (u == vec3(0.0f)) u = anyPerpendicular(dir);
  return j.twist != 0.0f ? glm::angleAxis(j.twist, dir) * u : u;
}

/// The aim turn in model space of a joint at `p` whose forward and up axes point along `f`
/// and `u` (model space; |f| = `f_length`): R_roll R_aim, cut to `max_angle`, then taken by
/// `weight`.
OSSA_F4_INLINE quat aimTurn(const vec3& p, const vec3& f, float f_length, const vec3& u, const vec3& pole,
                            const vec3& target, float weight, float max_angle) {
  const quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  const vec3 to_target = target - p;
  const float dist2 = glm::dot(to_target, to_target);
  if (weight <= 0.0f || dist2 < kEpsilon * kEpsilon) return identity;
  const vec3 d = to_target * simd::invSqrt(dist2);
  const Arc aim = arcParts(f, d, f_length);  // |d| = 1
  // Roll about d: the up axis (after the aim) towards the pole, both seen across d; the aim's
  // raw quaternion turns u to a multiple of where the aim takes it (normalised by the part).
  const vec3 up_now = orthogonalPart(turnScaled(aim.raw, u), d, 0.0f), up_want = orthogonalPart(pole, d);
  quat r = aim.unit();  // unit (to rounding): slerp() and Frame::toLocal normalise
  if (up_now != vec3(0.0f) && up_want != vec3(0.0f)) {
    const Arc roll = arcParts(up_now, up_want, 1.0f);
    r = scaled(product(roll.raw, r), roll.inv);  // the roll's normalisation beside the product
  }
  if (r.w < 0.0f) r = -r;  // the shortest arc
  return fromIdentity(limited(r, max_angle), weight);
}

}  // namespace

quat shortestArc(const vec3& from, const vec3& to) {
  const float lf = glm::length(from), lt = glm::length(to);
  if (lf < kEpsilon || lt < kEpsilon) return quat(1.0f, 0.0f, 0.0f, 0.0f);
  const vec3 f = from / lf, t = to / lt;
  const float c = glm::dot(f, t);
  if (c < -1.0f + 1e-6f) {  // opposite: half a turn about any axis orthogonal to f
    vec3 axis = glm::cross(f, vec3(1.0f, 0.0f, 0.0f));
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(f, vec3(0.0f, 1.0f, 0.0f));
    return glm::angleAxis(3.14159265f, glm::normalize(axis));
  }
  const vec3 axis = glm::cross(f, t);
  return glm::normalize(quat(1.0f + c, axis.x, axis.y, axis.z));
}

bool TwoBoneIKJob::validate() const {
  if (!start_correction || !mid_correction) return false;
  if (!(weight >= 0.0f && weight <= 1.0f) || !(soften > 0.0f && soften <= 1.0f) || !std::isfinite(twist)) return false;
  if (!finite(start_joint) || !finite(mid_joint) || !finite(end_joint) || !finite(target) || !finite(pole)) return false;
  return glm::length(position(mid_joint) - position(start_joint)) > kEpsilon &&
         glm::length(position(end_joint) - position(mid_joint)) > kEpsilon;
}

namespace {
/// TwoBoneIKJob::run() after validate(), its results in `cs`, `cm` and `reached` (inlined
/// into solveTwoBone: no round trip of the corrections through memory). With `unit_start`
/// false a full-weight `cs` is left for IkPose's turn to normalise with the rotation.
OSSA_F4_INLINE void solveChain(const TwoBoneIKJob& j, quat& cs, quat& cm, bool& reached, bool unit_start = true) {
  const mat4 &start_joint = j.start_joint, &mid_joint = j.mid_joint, &end_joint = j.end_joint;
  const vec3& target = j.target;
  const float weight = j.weight;
  const quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  const vec3 s = position(start_joint), m = position(mid_joint), e = position(end_joint);
  const float a = glm::length(m - s), b = glm::length(e - m);
  const vec3 to_target = target - s;
  const float dist2 = glm::dot(to_target, to_target);
  const float inv_dist = dist2 > kEpsilon * kEpsilon ? simd::invSqrt(dist2) : 0.0f, dist = dist2 * inv_dist;
  const vec3 dir = inv_dist > 0.0f ? to_target * inv_dist : glm::normalize(e - s + vec3(0.0f, kEpsilon, 0.0f));
  const float lo = std::abs(a - b), hi = a + b;
  const float d = std::clamp(softened(dist, hi, j.soften), lo, hi);
  reached = dist >= lo - 1e-6f * hi && dist <= hi * (1.0f + 1e-6f) && d == dist;
  if (weight <= 0.0f) {
    cs = cm = identity;
    return;
  }
  const vec3 u = bendDirection(j, dir, s, m);
  const float inv_d = d == dist ? inv_dist : 1.0f / d;  // 1 / d without a division when not softened or clamped
  const float cos_a = d > kEpsilon ? std::clamp((a * a + d * d - b * b) * (0.5f / a) * inv_d, -1.0f, 1.0f) : 0.0f;
  const float sin_a = std::sqrt(std::max(0.0f, 1.0f - cos_a * cos_a));
  const vec3 m2 = s + a * (cos_a * dir + sin_a * u);
  const vec3 e2 = s + d * dir;
  // c_start = Qs^-1 R1 Qs: R1 with its axis seen in the start joint's frame; and
  // c_mid = Qm^-1 R1^-1 R2 R1 Qm = the arc from (e - m) to R1^-1 (e' - m') in the middle's.
  const quat r1 = arc(m - s, m2 - s, a * a);  // |m' - s| = a
  const Frame fs(start_joint), fm(mid_joint);
  cs = unit_start || weight < 1.0f ? fromIdentity(fs.toLocal(r1), weight) : fs.seenLocally(r1);
  const vec3 to_end = fm.toLocal(glm::conjugate(r1) * (e2 - m2));  // |e' - m'| = b; r1 unit: its inverse
  cm = fromIdentity(arc(fm.toLocal(e - m), to_end, b * b), weight);
}
}  // namespace

bool TwoBoneIKJob::run() const {
  if (!validate()) return false;
  bool r = false;
  solveChain(*this, *start_correction, *mid_correction, r);
  if (reached) *reached = r;
  return true;
}

bool AimIKJob::validate() const {
  if (!correction || !(weight >= 0.0f && weight <= 1.0f) || !(max_angle > 0.0f)) return false;
  if (!finite(joint) || !finite(forward) || !finite(up) || !finite(pole) || !finite(target)) return false;
  return glm::length(forward) > kEpsilon;
}

bool AimIKJob::run() const {
  if (!validate()) return false;
  const Frame frame(joint);
  const quat r = aimTurn(position(joint), frame.fromLocal(forward), glm::length(forward), frame.fromLocal(up), pole,
                         target, weight, max_angle);
  *correction = frame.toLocal(r);
  return true;
}

mat4 IkPose::compose(std::int32_t joint) const {
  const std::int32_t p = parents[static_cast<std::size_t>(joint)];
  mat4 out;
  detail::compose(p < 0 ? root : model[static_cast<std::size_t>(p)], local[static_cast<std::size_t>(joint)], out);
  return out;
}

namespace {
// IkPose::dirty marks: the model matrix was written (refresh or flush), the local pose was
// changed (apply, translate), and it changed since its model matrix was last composed (the
// matrix is stale). With IkPose::original the first write or change saves the matrix before.
constexpr std::uint8_t kWritten = 1, kChanged = 2, kStale = 4;

/// Composes `joint`'s model matrix and every descendant's again (they come after it).
void recompose(IkPose& pose, std::int32_t joint) {
  const auto j = static_cast<std::size_t>(joint);
  pose.model[j] = pose.compose(joint);
  for (std::size_t i = j + 1; i < pose.parents.size(); ++i) {
    std::int32_t p = pose.parents[i];
    while (p > joint) p = pose.parents[static_cast<std::size_t>(p)];
    if (p == joint) pose.model[i] = pose.compose(static_cast<std::int32_t>(i));
  }
}

/// With marks: saves `joint`'s model matrix in IkPose::original when it is first touched.
void keepOriginal(IkPose& pose, std::size_t joint) {
  if (pose.original.size() == pose.dirty.size() && pose.dirty[joint] == 0) pose.original[joint] = pose.model[joint];
}

/// With marks: writes `joint`'s composed model matrix (no longer stale).
void write(IkPose& pose, std::size_t joint) {
  keepOriginal(pose, joint);
  const std::int32_t p = pose.parents[joint];
  detail::compose(p < 0 ? pose.root : pose.model[static_cast<std::size_t>(p)], pose.local[joint], pose.model[joint]);
  pose.dirty[joint] = static_cast<std::uint8_t>((pose.dirty[joint] & ~kStale) | kWritten);
}

/// `joint`'s local pose changed: with marks, it is marked stale (refresh or flush composes
/// it when read); else it and its subtree are composed again.
void changed(IkPose& pose, std::int32_t joint) {
  if (pose.dirty.empty()) return recompose(pose, joint);
  const auto j = static_cast<std::size_t>(joint);
  keepOriginal(pose, j);
  pose.dirty[j] |= kChanged | kStale;
}

/// IkPose::apply, inlined into the solvers (the correction in registers).
OSSA_F4_INLINE void turn(IkPose& pose, std::int32_t joint, quat correction) {
  const auto j = static_cast<std::size_t>(joint);
  pose.local[j].rotation = unit(product(pose.local[j].rotation, correction));
  changed(pose, joint);
}

/// An affine matrix (bottom row 0 0 0 1) in four registers, to multiply others by.
struct Affine {
  simd::F4 c0, c1, c2, c3;
  explicit Affine(const mat4& a) {
    const float* f = &a[0][0];
    c0 = simd::load(f), c1 = simd::load(f + 4), c2 = simd::load(f + 8), c3 = simd::load(f + 12);
  }
  /// out = this * b (b affine): three (four) of its columns per column of the product.
  /// Column c of out reads column c of b alone, so `out` may be `b`.
  OSSA_F4_INLINE void times(const mat4& in, mat4& out) const {
    using simd::splat;
    for (int c = 0; c < 3; ++c) simd::store(&out[c][0], c0 * splat(in[c][0]) + c1 * splat(in[c][1]) + c2 * splat(in[c][2]));
    simd::store(&out[3][0], c0 * splat(in[3][0]) + c1 * splat(in[3][1]) + c2 * splat(in[3][2]) + c3);
  }
};

/// out = now * before^-1 for affine `now` and `before` (bottom rows 0 0 0 1), four lanes at
/// a time: the rows of before's 3x3 inverse are the cross products of its columns over the
/// determinant (its cofactors), so column k of the product is the sum of now's columns
/// times lane k of those rows; its translation is now's minus the product's 3x3 times before's.
OSSA_F4_INLINE void delta(const mat4& now, const mat4& before, mat4& out) {
  using simd::lane;
  const float *b = &before[0][0], *n = &now[0][0];
  const simd::F4 b0 = simd::load(b), b1 = simd::load(b + 4), b2 = simd::load(b + 8), b3 = simd::load(b + 12);
  const simd::F4 r0 = simd::cross3(b1, b2), r1 = simd::cross3(b2, b0), r2 = simd::cross3(b0, b1);
  const simd::F4 m = b0 * r0, inv = simd::splat(1.0f) / (lane<0>(m) + lane<1>(m) + lane<2>(m));
  const simd::F4 n0 = simd::load(n), n1 = simd::load(n + 4), n2 = simd::load(n + 8), n3 = simd::load(n + 12);
  const simd::F4 i0 = r0 * inv, i1 = r1 * inv, i2 = r2 * inv;
  const simd::F4 d0 = n0 * lane<0>(i0) + n1 * lane<0>(i1) + n2 * lane<0>(i2);
  const simd::F4 d1 = n0 * lane<1>(i0) + n1 * lane<1>(i1) + n2 * lane<1>(i2);
  const simd::F4 d2 = n0 * lane<2>(i0) + n1 * lane<2>(i1) + n2 * lane<2>(i2);
  float* o = &out[0][0];
  simd::store(o, d0);
  simd::store(o + 4, d1);
  simd::store(o + 8, d2);
  simd::store(o + 12, n3 - (d0 * lane<0>(b3) + d1 * lane<1>(b3) + d2 * lane<2>(b3)));
}

/// Joints from `i` on moved by slot `slot`'s D while they are unchanged and under it; returns
/// the first joint that is not (a loop without calls, D in registers).
std::size_t moveRun(IkPose& pose, std::size_t i, std::uint8_t slot, const Affine& d) {
  const std::size_t n = pose.parents.size();
  for (; i < n; ++i) {
    const std::int32_t p = pose.parents[i];
    const std::uint8_t mark = pose.dirty[i];
    if ((mark & kChanged) || p < 0 || pose.dirty[static_cast<std::size_t>(p)] != slot) break;
    d.times(mark ? pose.original[i] : pose.model[i], pose.model[i]);
    pose.dirty[i] = slot;
  }
  return i;
}

/// flush() with IkPose::original: each changed joint's subtree moves with it, model =
/// D * model before (D = the changed joint's model now * its model before^-1, kept in its
/// `original`): no chain of compositions from parent to child. In the pass dirty[i] is the
/// slot of the D that moves joint i (owner[slot - 1] holds it), or kCompose when the slots
/// ran out (that subtree is composed).
void flushMoved(IkPose& pose, std::size_t first) {
  constexpr std::uint8_t kCompose = 255;
  std::size_t owner[kCompose - 1];
  std::uint8_t used = 0;
  for (std::size_t i = first; i < pose.parents.size();) {
    const std::int32_t p = pose.parents[i];
    const std::uint8_t mark = pose.dirty[i], up = p < 0 ? 0 : pose.dirty[static_cast<std::size_t>(p)];
    if (mark & kChanged || up == kCompose) {
      // A changed joint composed since its change, under joints that do not move, is current.
      if ((mark & kStale) || up != 0)
        detail::compose(p < 0 ? pose.root : pose.model[static_cast<std::size_t>(p)], pose.local[i], pose.model[i]);
      if (up == kCompose || used == kCompose - 1) {
        pose.dirty[i++] = kCompose;
        continue;
      }
      delta(pose.model[i], pose.original[i], pose.original[i]);
      owner[used] = i;
      pose.dirty[i++] = ++used;
    } else if (up != 0) {
      i = moveRun(pose, i, up, Affine(pose.original[owner[up - 1]]));
    } else {
      pose.dirty[i++] = 0;
    }
  }
}
}  // namespace

void IkPose::apply(std::int32_t joint, const quat& correction) { turn(*this, joint, correction); }

void IkPose::translate(std::int32_t joint, const vec3& offset) {
  const auto j = static_cast<std::size_t>(joint);
  const std::int32_t p = parents[j];
  if (p >= 0) refresh(p);  // its parent's matrix current (with marks)
  const mat4 parent = p < 0 ? root : model[static_cast<std::size_t>(p)];
  local[j].translation += glm::inverse(mat3(parent)) * offset;
  changed(*this, joint);
}

void IkPose::refresh(std::int32_t joint) {
  if (dirty.empty()) return;
  std::int32_t path[64];
  // The path from `joint` up; compose below the topmost marked joint, and from it when stale.
  int count = 0, top = -1;
  for (std::int32_t j = joint; j >= 0 && count < 64; j = parents[static_cast<std::size_t>(j)]) {
    path[count] = j;
    const std::uint8_t mark = dirty[static_cast<std::size_t>(j)];
    if (mark && (j != joint || (mark & kStale))) top = count;
    ++count;
  }
  if (count == 64) {  // deeper than the path holds: compose every marked subtree now
    flush();
    return;
  }
  if (top < 0) return;
  const int from = (dirty[static_cast<std::size_t>(path[top])] & kStale) ? top : top - 1;
  for (int k = from; k >= 0; --k) write(*this, static_cast<std::size_t>(path[k]));
}

void IkPose::flush() {
  if (dirty.empty()) return;
  const std::size_t n = parents.size();
  std::size_t first = 0;
  while (first < n && !dirty[first]) ++first;
  if (first == n) return;
  if (original.size() == n) {
    flushMoved(*this, first);
  } else {
    for (std::size_t i = first; i < n; ++i) {
      const std::int32_t p = parents[i];
      if ((dirty[i] & kStale) || (p >= 0 && dirty[static_cast<std::size_t>(p)])) {
        model[i] = compose(static_cast<std::int32_t>(i));
        dirty[i] = kWritten;
      }
    }
  }
  std::fill(dirty.begin() + static_cast<std::ptrdiff_t>(first), dirty.end(), std::uint8_t{0});
}

bool solveTwoBone(IkPose& pose, std::int32_t end, const vec3& target, const vec3& pole, float weight, float soften,
                  float twist) {
  const auto n = static_cast<std::int32_t>(pose.parents.size());
  if (end < 0 || end >= n || pose.local.size() != pose.parents.size() || pose.model.size() != pose.parents.size()) return false;
  const std::int32_t mid = pose.parents[static_cast<std::size_t>(end)];
  const std::int32_t start = mid < 0 ? -1 : pose.parents[static_cast<std::size_t>(mid)];
  if (start < 0) return false;
  pose.refresh(end);
  quat cs, cm;
  bool reached = false;
  TwoBoneIKJob job;
  job.start_joint = pose.model[static_cast<std::size_t>(start)];
  job.mid_joint = pose.model[static_cast<std::size_t>(mid)];
  job.end_joint = pose.model[static_cast<std::size_t>(end)];
  job.target = target;
  job.pole = pole;
  job.weight = weight;
  job.soften = soften;
  job.twist = twist;
  job.start_correction = &cs;
  job.mid_correction = &cm;
  if (!job.validate()) return false;
  solveChain(job, cs, cm, reached, false);
  if (weight <= 0.0f) return reached;  // the pose stays as it was, bit for bit
  turn(pose, start, cs);
  turn(pose, mid, cm);  // with marks both are stale now: the next refresh or flush composes them
  return reached;
}

bool isChain(std::span<const std::int32_t> parents, std::span<const std::int32_t> joints) {
  const auto n = static_cast<std::int32_t>(parents.size());
  for (std::size_t k = 0; k < joints.size(); ++k) {
    if (joints[k] < 0 || joints[k] >= n) return false;
    if (k == 0) continue;
    std::int32_t p = parents[static_cast<std::size_t>(joints[k])];
    while (p >= 0 && p != joints[k - 1]) p = parents[static_cast<std::size_t>(p)];
    if (p != joints[k - 1]) return false;
  }
  return !joints.empty();
}

namespace {
/// The model-space turn of the aim chain's tip towards `target` from where it is now, by
/// `weight` within `max_angle` (its matrix current).
quat tipTurn(const IkPose& pose, const AimChain& chain, const vec3& target, float weight,
                            float max_angle) {
  const mat4& m = pose.model[static_cast<std::size_t>(chain.joints.back())];
  const Frame at_tip(m);
  return aimTurn(position(m), at_tip.fromLocal(chain.forward), glm::length(chain.forward), at_tip.fromLocal(chain.up),
                 chain.pole, target, weight, max_angle);
}
}  // namespace

bool solveAim(IkPose& pose, const AimChain& chain, const vec3& target) {
  const std::size_t n = chain.joints.size();
  if (chain.weights.size() != n || chain.max_angles.size() != n || !isChain(pose.parents, chain.joints)) return false;
  if (!finite(chain.forward) || !finite(chain.up) || !finite(chain.pole) || !finite(target) ||
      glm::length(chain.forward) <= kEpsilon)
    return false;
  const std::int32_t tip = chain.joints[n - 1];
  pose.refresh(tip);  // the path down to the tip passes through every joint of the chain
  for (std::size_t k = 0; k < n; ++k) {
    const float weight = chain.weights[k], max_angle = chain.max_angles[k];
    if (!(weight >= 0.0f && weight <= 1.0f) || !(max_angle > 0.0f)) return false;
    if (!finite(pose.model[static_cast<std::size_t>(chain.joints[k])])) return false;
  }
  if (n > 1) {
    // The joints below the tip share the tip's full turn: each takes its weight's share of
    // what is left, within its limit. The shares keep that turn's axis, so they commute and
    // each is seen in its joint's frame as it was before the others turned.
    quat left = tipTurn(pose, chain, target, 1.0f, 3.14159265f);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      if (chain.weights[k] <= 0.0f) continue;
      const quat r = fromIdentity(limited(left, chain.max_angles[k]), chain.weights[k]);
      turn(pose, chain.joints[k], Frame(pose.model[static_cast<std::size_t>(chain.joints[k])]).seenLocally(r));
      left = product(left, glm::conjugate(r));
      if (left.w < 0.0f) left = -left;
    }
    pose.refresh(tip);  // the tip aims from where they put it
  }
  if (chain.weights[n - 1] <= 0.0f) return true;
  const quat r = tipTurn(pose, chain, target, chain.weights[n - 1], chain.max_angles[n - 1]);
  turn(pose, tip, Frame(pose.model[static_cast<std::size_t>(tip)]).seenLocally(r));
  return true;
}

}  // namespace ossa::anim

namespace ossa {

Result<AimGoal> lookAtGoal(const SkeletonData& skeleton, std::int32_t tip) {
  const auto n = static_cast<std::int32_t>(skeleton.size());
  if (tip < 0 || tip >= n || skeleton.parents[static_cast<std::size_t>(tip)] < 0)
    return makeError(Errc::invalid_argument, "a look-at needs a joint with a parent");
  AimGoal g;
  std::int32_t j = tip;
  for (int k = 0; k < 3 && j >= 0; ++k, j = skeleton.parents[static_cast<std::size_t>(j)]) g.chain.insert(g.chain.begin(), j);
  static constexpr float kWeights[3] = {0.3f, 0.5f, 1.0f}, kLimits[3] = {30.0f, 40.0f, 60.0f};
  const std::size_t first = 3 - g.chain.size();
  for (std::size_t k = 0; k < g.chain.size(); ++k) {
    g.weights.push_back(kWeights[first + k]);
    g.max_angles.push_back(glm::radians(kLimits[first + k]));
  }
  // The tip's rest rotation in model space, from the rest pose of its ancestors.
  quat rest(1.0f, 0.0f, 0.0f, 0.0f);
  for (std::int32_t a = tip; a >= 0; a = skeleton.parents[static_cast<std::size_t>(a)])
    rest = skeleton.rest[static_cast<std::size_t>(a)].rotation * rest;
  const quat inv = glm::inverse(glm::normalize(rest));
  g.forward = glm::normalize(inv * vec3(0.0f, 0.0f, 1.0f));
  g.up = glm::normalize(inv * vec3(0.0f, 1.0f, 0.0f));
  return g;
}

IkScratch& ikScratch(World& world, Entity e, std::size_t joints) {
  IkScratch* s = world.try_get<IkScratch>(e);
  if (!s) s = &world.add<IkScratch>(e);  // a type the views do not iterate: allowed (ecs/world.hpp)
  if (s->dirty.size() != joints) {
    s->dirty.assign(joints, 0);
    s->original.resize(joints);
  }
  return *s;
}

void solveIkGoals(World& world) {
  for (auto [e, goals, skel, transform] : world.view<const IkGoals, Skeleton, const Transform>()) {
    if (!skel.asset || skel.local.size() != skel.asset->size() || skel.model.size() != skel.asset->size()) continue;
    const mat4 to_model = glm::inverse(transform.world);
    IkScratch& scratch = ikScratch(world, e, skel.asset->size());
    anim::IkPose pose{skel.asset->parents, skel.local, skel.model, mat4(1.0f), scratch.dirty, scratch.original};
    for (const TwoBoneGoal& g : goals.two_bone)
      anim::solveTwoBone(pose, g.end, vec3(to_model * vec4(g.target, 1.0f)), mat3(to_model) * g.pole, g.weight, g.soften);
    for (const AimGoal& g : goals.aims) {
      anim::AimChain chain{g.chain, g.weights, g.max_angles, g.forward, g.up, mat3(to_model) * vec3(0.0f, 1.0f, 0.0f)};
      anim::solveAim(pose, chain, vec3(to_model * vec4(g.target, 1.0f)));
    }
    pose.flush();
  }
}

}  // namespace ossa
