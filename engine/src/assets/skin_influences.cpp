#include "ossa/assets/skin_influences.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

namespace ossa {
namespace {

/// A vertex's few influences, sorted stably in place: insertion sort, which
/// neither allocates nor calls out (std::stable_sort takes a temporary buffer
/// from the heap on every call); std::stable_sort above 16 (a hostile file).
template <class T, class Less>
void insertionSort(T* v, std::size_t n, Less less) {
  if (n > 16) {
    std::stable_sort(v, v + n, less);
    return;
  }
  for (std::size_t i = 1; i < n; ++i) {
    T x = v[i];
    std::size_t j = i;
    for (; j > 0 && less(x, v[j - 1]); --j) v[j] = v[j - 1];
    v[j] = x;
  }
}

bool usable(const RawInfluence& in) {
  return in.joint >= 0 && in.joint <= 65535 && in.weight > 0.0f && std::isfinite(in.weight);
}

/// out[rank[i]] = in[i] for a permutation `rank` of 0..3, as selects in registers:
/// stores to computed slots and a reload of all four stall on store forwarding.
void placeByRank(const unsigned* rank, const float* weight, const std::uint32_t* joint, float* w, std::uint32_t* jt) {
#if defined(__SSE2__)
  const __m128i slot = _mm_set_epi32(3, 2, 1, 0);
  __m128 wv = _mm_setzero_ps();
  __m128i jv = _mm_setzero_si128();
  for (int i = 0; i < 4; ++i) {
    const __m128i here = _mm_cmpeq_epi32(_mm_set1_epi32(static_cast<int>(rank[i])), slot);
    wv = _mm_or_ps(wv, _mm_and_ps(_mm_castsi128_ps(here), _mm_set1_ps(weight[i])));
    jv = _mm_or_si128(jv, _mm_and_si128(here, _mm_set1_epi32(static_cast<int>(joint[i]))));
  }
  _mm_storeu_ps(w, wv);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(jt), jv);
#else
  for (int i = 0; i < 4; ++i) {
    w[rank[i]] = weight[i];
    jt[rank[i]] = joint[i];
  }
#endif
}

/// The common case, a vertex of at most kMaxInfluences pairs (glTF gives four):
/// when the usable pairs' joints are distinct there is nothing to merge or drop,
/// and (weight descending, joint ascending) is a total order on them, so placing
/// each pair at its rank in that order gives packUsable's result exactly. The
/// order is compared as 64-bit keys: a positive float's bits order as its value,
/// so the complemented bits put the largest weight first and the joint breaks
/// ties; unusable pairs get distinct keys above every usable one. Ranks come from
/// the six pairwise compares (no data-dependent branch: how many pairs are usable
/// varies from vertex to vertex, and a branch on it is mispredicted about every
/// other time). False when two usable pairs share a joint (the general path).
bool packFew(std::span<const RawInfluence> in, PackedInfluences& out) {
  static_assert(kMaxInfluences == 4);
  // Written out with masks and 0/1 arithmetic: GCC turns the plain ternaries and
  // loops into branches and memory round trips here.
  std::uint64_t key[4];
  unsigned use[4];
  std::uint32_t joint[4];
  float weight[4];
  for (std::size_t i = 0; i < 4; ++i) {
    const RawInfluence r = i < in.size() ? in[i] : RawInfluence{};
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(r.weight);
    use[i] = static_cast<unsigned>(static_cast<std::uint32_t>(r.joint) <= 65535u) & static_cast<unsigned>(r.weight > 0.0f) &
             static_cast<unsigned>((bits & 0x7f800000u) != 0x7f800000u);  // joint in 0..65535, weight positive and finite
    const std::uint32_t m32 = 0u - use[i];
    const std::uint64_t m64 = 0u - static_cast<std::uint64_t>(use[i]);
    joint[i] = static_cast<std::uint32_t>(r.joint) & m32;
    weight[i] = std::bit_cast<float>(bits & m32);
    key[i] = (((std::uint64_t{~bits} << 32) | joint[i]) & m64) | ((~std::uint64_t{0} - i) & ~m64);
  }
  const auto lt = [&](int i, int j) { return static_cast<unsigned>(key[i] < key[j]); };
  const unsigned b01 = lt(0, 1), b02 = lt(0, 2), b03 = lt(0, 3), b12 = lt(1, 2), b13 = lt(1, 3), b23 = lt(2, 3);
  const unsigned rank[4] = {3u - b01 - b02 - b03, b01 + 2u - b12 - b13, b02 + b12 + 1u - b23, b03 + b13 + b23};
  const auto same = [&](int i, int j) { return use[i] & use[j] & static_cast<unsigned>(joint[i] == joint[j]); };
  if (same(0, 1) | same(0, 2) | same(0, 3) | same(1, 2) | same(1, 3) | same(2, 3)) return false;
  float w[4];
  std::uint32_t jt[4];
  placeByRank(rank, weight, joint, w, jt);
  out = PackedInfluences{};
  const int n = static_cast<int>(use[0] + use[1] + use[2] + use[3]);
  const float sum = ((w[0] + w[1]) + w[2]) + w[3];  // largest first, as packUsable adds (the unused add +0)
  if (n == 0 || !(sum > 0.0f) || !std::isfinite(sum)) return true;
  out.count = n;
  for (int k = 0; k < 4; ++k) {
    out.joints[k] = static_cast<std::uint16_t>(jt[k]);
    out.weights[k] = w[k] / sum;
  }
  return true;
}

/// The packing itself, over any random-access buffer of `n` usable pairs (a vector,
/// or a vertex's few pairs on the stack): merge repeated joints (stable sort by joint,
/// the file's order among equals, then sum runs), keep the kMaxInfluences largest
/// (stable: the smaller joint first among equal weights), renormalise.
PackedInfluences packUsable(RawInfluence* p, std::size_t n, bool* dropped) {
  auto byJoint = [](const RawInfluence& a, const RawInfluence& b) { return a.joint < b.joint; };
  auto byWeight = [](const RawInfluence& a, const RawInfluence& b) { return a.weight > b.weight; };
  insertionSort(p, n, byJoint);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (m > 0 && p[m - 1].joint == p[i].joint) p[m - 1].weight += p[i].weight;
    else p[m++] = p[i];
  }
  insertionSort(p, m, byWeight);
  if (m > static_cast<std::size_t>(kMaxInfluences)) {
    if (dropped) *dropped = true;
    m = kMaxInfluences;
  }
  float sum = 0.0f;
  for (std::size_t k = 0; k < m; ++k) sum += p[k].weight;
  PackedInfluences out;
  if (m == 0 || !(sum > 0.0f) || !std::isfinite(sum)) return out;
  out.count = static_cast<int>(m);
  for (std::size_t k = 0; k < m; ++k) {
    out.joints[static_cast<int>(k)] = static_cast<std::uint16_t>(p[k].joint);
    out.weights[static_cast<int>(k)] = p[k].weight / sum;
  }
  return out;
}

/// Any vertex: its usable pairs gathered (on the stack when few) and packUsable'd.
PackedInfluences packGeneral(std::span<const RawInfluence> in, std::vector<RawInfluence>& scratch, bool* dropped) {
  constexpr std::size_t kOnStack = 8;  // every vertex of every corpus file has fewer
  if (in.size() <= kOnStack) {
    RawInfluence local[kOnStack];
    std::size_t n = 0;
    for (const RawInfluence& r : in)
      if (usable(r)) local[n++] = r;
    return packUsable(local, n, dropped);
  }
  scratch.clear();
  for (const RawInfluence& r : in)
    if (usable(r)) scratch.push_back(r);
  return packUsable(scratch.data(), scratch.size(), dropped);
}

}  // namespace

PackedInfluences packInfluences(std::span<const RawInfluence> in, std::vector<RawInfluence>& scratch, bool* dropped) {
  if (dropped) *dropped = false;
  if (PackedInfluences out; in.size() <= static_cast<std::size_t>(kMaxInfluences) && packFew(in, out)) return out;
  return packGeneral(in, scratch, dropped);
}

void RawInfluences::addVertex(std::span<const RawInfluence> pairs) {
  if (first.empty()) first.push_back(0);
  influences.insert(influences.end(), pairs.begin(), pairs.end());
  first.push_back(static_cast<std::uint32_t>(influences.size()));
}

namespace {

/// Packs vertex v of `out` from its pairs (the four-pair path in place: a
/// returned copy stalls on store forwarding) and counts it. `few`: whether the
/// four-pair path may take it (false for a vertex already known to repeat a joint).
void packVertex(std::span<const RawInfluence> pairs, std::vector<RawInfluence>& scratch, PackedSkin& out, std::size_t v,
                bool few = true) {
  PackedInfluences& dst = out.vertices[v];
  bool dropped = false;
  if (!few || pairs.size() > static_cast<std::size_t>(kMaxInfluences) || !packFew(pairs, dst))
    dst = packGeneral(pairs, scratch, &dropped);
  if (dropped) ++out.over_limit;
  if (dst.count == 0) ++out.unweighted;
}

}  // namespace

PackedSkin packSkin(const RawInfluences& raw) {
  PackedSkin out;
  const std::size_t n = raw.vertexCount();
  out.vertices.resize(n);
  std::vector<RawInfluence> scratch;
  scratch.reserve(8);
  for (std::size_t v = 0; v < n; ++v)
    packVertex({raw.influences.data() + raw.first[v], raw.first[v + 1] - raw.first[v]}, scratch, out, v);
  return out;
}

namespace {

#if defined(__SSE2__)
/// Transposes four rows of four 32-bit lanes.
void transpose(__m128i* r) {
  __m128 a = _mm_castsi128_ps(r[0]), b = _mm_castsi128_ps(r[1]), c = _mm_castsi128_ps(r[2]), d = _mm_castsi128_ps(r[3]);
  _MM_TRANSPOSE4_PS(a, b, c, d);
  r[0] = _mm_castps_si128(a), r[1] = _mm_castps_si128(b), r[2] = _mm_castps_si128(c), r[3] = _mm_castps_si128(d);
}

/// packFew() for four vertices of one set at once, one vertex per SSE lane: the
/// same masks, the same order (a sorting network on weight descending, joint
/// ascending, which is a total order on distinct joints), the same sum order and
/// divisions, so the same bits. Returns the 4-bit mask of the vertices with a
/// repeated usable joint, which the caller packs the general way instead.
int packFourVertices(const std::uint32_t* joints, const float* weights, PackedInfluences* out) {
  __m128 w[4];
  __m128i j[4], use[4];
  for (int v = 0; v < 4; ++v) {
    w[v] = _mm_loadu_ps(weights + 4 * v);
    j[v] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(joints + 4 * v));
  }
  _MM_TRANSPOSE4_PS(w[0], w[1], w[2], w[3]);  // w[k], j[k]: slot k of the four vertices
  transpose(j);
  const __m128i zero = _mm_setzero_si128(), exponent = _mm_set1_epi32(0x7f800000);
  const auto finite = [&](__m128 x) {
    return _mm_xor_si128(_mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(x), exponent), exponent), _mm_set1_epi32(-1));
  };
  for (int k = 0; k < 4; ++k) {  // usable: joint 0..65535, weight positive and finite; else (0, 0)
    const __m128i joint_ok = _mm_cmpeq_epi32(_mm_and_si128(j[k], _mm_set1_epi32(static_cast<int>(0xFFFF0000u))), zero);
    use[k] = _mm_and_si128(_mm_and_si128(joint_ok, _mm_castps_si128(_mm_cmpgt_ps(w[k], _mm_setzero_ps()))), finite(w[k]));
    w[k] = _mm_and_ps(w[k], _mm_castsi128_ps(use[k]));
    j[k] = _mm_and_si128(j[k], use[k]);
  }
  __m128i repeated = zero;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      repeated = _mm_or_si128(repeated, _mm_and_si128(_mm_and_si128(use[a], use[b]), _mm_cmpeq_epi32(j[a], j[b])));
  const auto order = [&](int a, int b) {  // slot a takes the pair that comes first
    const __m128i swap = _mm_or_si128(_mm_castps_si128(_mm_cmpgt_ps(w[b], w[a])),
                                      _mm_and_si128(_mm_castps_si128(_mm_cmpeq_ps(w[b], w[a])), _mm_cmplt_epi32(j[b], j[a])));
    const __m128 tw = _mm_and_ps(_mm_xor_ps(w[a], w[b]), _mm_castsi128_ps(swap));
    const __m128i tj = _mm_and_si128(_mm_xor_si128(j[a], j[b]), swap);
    w[a] = _mm_xor_ps(w[a], tw), w[b] = _mm_xor_ps(w[b], tw);
    j[a] = _mm_xor_si128(j[a], tj), j[b] = _mm_xor_si128(j[b], tj);
  };
  order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
  const __m128 sum = _mm_add_ps(_mm_add_ps(_mm_add_ps(w[0], w[1]), w[2]), w[3]);
  const __m128i valid = _mm_and_si128(_mm_castps_si128(_mm_cmpgt_ps(sum, _mm_setzero_ps())), finite(sum));
  for (int k = 0; k < 4; ++k) {
    w[k] = _mm_and_ps(_mm_div_ps(w[k], sum), _mm_castsi128_ps(valid));
    j[k] = _mm_and_si128(j[k], valid);
  }
  const __m128i n = _mm_and_si128(_mm_sub_epi32(zero, _mm_add_epi32(_mm_add_epi32(use[0], use[1]), _mm_add_epi32(use[2], use[3]))), valid);
  _MM_TRANSPOSE4_PS(w[0], w[1], w[2], w[3]);  // back to one vertex per register
  transpose(j);
  alignas(16) std::int32_t counts[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(counts), n);
  for (int v = 0; v < 4; ++v) {
    // 0..65535 to 16 bits: shifted into the signed range for the saturating pack, then back.
    const __m128i shifted = _mm_sub_epi32(j[v], _mm_set1_epi32(32768));
    const __m128i packed = _mm_xor_si128(_mm_packs_epi32(shifted, shifted), _mm_set1_epi16(static_cast<short>(0x8000)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(&out[v].joints), packed);
    _mm_storeu_ps(&out[v].weights[0], w[v]);
    out[v].count = counts[v];
  }
  return _mm_movemask_ps(_mm_castsi128_ps(repeated));
}
#endif

}  // namespace

PackedSkin packSkinSets(std::span<const InfluenceSet> sets, std::size_t count) {
  PackedSkin out;
  out.vertices.resize(count);
  std::vector<RawInfluence> pairs(4 * sets.size()), scratch;
  const auto one = [&](std::size_t v, bool few) {
    for (std::size_t s = 0; s < sets.size(); ++s)
      for (std::size_t k = 0; k < 4; ++k)
        pairs[s * 4 + k] = {static_cast<std::int32_t>(sets[s].joints[v * 4 + k]), sets[s].weights[v * 4 + k]};
    packVertex(pairs, scratch, out, v, few);
  };
  std::size_t v = 0;
#if defined(__SSE2__)
  static_assert(sizeof(u16vec4) == 8 && sizeof(vec4) == 16, "PackedInfluences holds 4 x u16 and 4 x float");
  for (; sets.size() == 1 && v + 4 <= count; v += 4) {
    const int repeated = packFourVertices(&sets[0].joints[v * 4], &sets[0].weights[v * 4], &out.vertices[v]);
    for (std::size_t i = 0; i < 4; ++i) {
      if ((repeated >> i) & 1) one(v + i, false);
      else if (out.vertices[v + i].count == 0) ++out.unweighted;
    }
  }
#endif
  for (; v < count; ++v) one(v, true);
  return out;
}

std::string influenceWarning(std::string_view subject, const PackedSkin& packed) {
  if (packed.over_limit == 0) return {};
  return std::string(subject) + ": " + std::to_string(packed.over_limit) + " vertices have more than " +
         std::to_string(kMaxInfluences) + " influences; the " + std::to_string(kMaxInfluences) +
         " largest are kept and renormalised";
}

void applySkin(MeshData& m, const PackedSkin& packed, std::span<const std::uint32_t> index, std::uint16_t fallback_joint) {
  const std::size_t n = m.positions.size();
  m.joints.resize(n);
  m.weights.resize(n);
  m.max_influences = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const PackedInfluences& pk = packed.vertices[index[v]];
    if (pk.count == 0) {
      m.joints[v] = u16vec4(fallback_joint, 0, 0, 0);
      m.weights[v] = vec4(1, 0, 0, 0);
      m.max_influences = std::max(m.max_influences, 1);
    } else {
      m.joints[v] = pk.joints;
      m.weights[v] = pk.weights;
      m.max_influences = std::max(m.max_influences, pk.count);
    }
  }
}

void applySkin(MeshData& m, const PackedSkin& packed, std::uint16_t fallback_joint) {
  applySkin(m, packed, m.source_index, fallback_joint);
}

void bindRigid(MeshData& m, std::int32_t node) {
  m.skin = SkinData{};
  m.skin.joints = {node};
  m.skin.inverse_bind = {mat4(1.0f)};
  m.skin.rigid = true;
  m.joints.assign(m.positions.size(), u16vec4(0));
  m.weights.assign(m.positions.size(), vec4(1, 0, 0, 0));
  m.max_influences = m.positions.empty() ? 0 : 1;
}

}  // namespace ossa
