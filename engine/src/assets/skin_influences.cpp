#include "ossa/assets/skin_influences.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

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

/// Sorts four keys ascending with a min/max network (no data-dependent branch).
void sortFour(std::uint64_t* key) {
  auto order = [key](int a, int b) {
    const std::uint64_t lo = std::min(key[a], key[b]), hi = std::max(key[a], key[b]);
    key[a] = lo;
    key[b] = hi;
  };
  order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
}

constexpr std::uint64_t kNoKey = ~std::uint64_t{0};

/// The common case, a vertex of at most kMaxInfluences pairs (glTF gives four): the
/// usable ones become 64-bit keys, and if their joints are distinct there is nothing
/// to merge or drop and (weight descending, joint ascending) is a total order, so
/// sorting by it gives packUsable's result exactly. A positive float's bits order as
/// its value: the complemented bits put the largest weight first, the joint breaks
/// ties, and an unusable pair's key (all ones) sorts last. False when two usable pairs
/// share a joint (the caller takes the general path).
bool packFew(std::span<const RawInfluence> in, PackedInfluences& out) {
  static_assert(kMaxInfluences == 4);
  // Fixed trip counts and selects, not branches: how many pairs are usable varies
  // from vertex to vertex, and a branch on it is mispredicted about every other time.
  std::uint64_t key[4] = {kNoKey, kNoKey, kNoKey, kNoKey};
  for (std::size_t i = 0; i < in.size(); ++i)
    key[i] = usable(in[i]) ? (std::uint64_t{~std::bit_cast<std::uint32_t>(in[i].weight)} << 32) |
                                 static_cast<std::uint32_t>(in[i].joint)
                           : kNoKey;
  sortFour(key);
  bool repeated = false;
  for (int i = 1; i < 4; ++i)
    for (int j = 0; j < i; ++j)
      repeated |= key[i] != kNoKey && (key[i] & 0xFFFFFFFFu) == (key[j] & 0xFFFFFFFFu);
  if (repeated) return false;
  float w[4];
  float sum = 0.0f;  // the usable weights, largest first; adding +0 for the rest changes nothing
  int n = 0;
  for (int k = 0; k < 4; ++k) {
    w[k] = key[k] == kNoKey ? 0.0f : std::bit_cast<float>(~static_cast<std::uint32_t>(key[k] >> 32));
    n += key[k] == kNoKey ? 0 : 1;
    sum += w[k];
  }
  out = PackedInfluences{};
  if (n == 0 || !(sum > 0.0f) || !std::isfinite(sum)) return true;
  out.count = n;
  for (int k = 0; k < 4; ++k) {
    out.joints[k] = static_cast<std::uint16_t>(key[k] == kNoKey ? 0 : key[k] & 0xFFFFu);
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

}  // namespace

PackedInfluences packInfluences(std::span<const RawInfluence> in, std::vector<RawInfluence>& scratch, bool* dropped) {
  if (dropped) *dropped = false;
  if (PackedInfluences out; in.size() <= static_cast<std::size_t>(kMaxInfluences) && packFew(in, out)) return out;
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

void RawInfluences::addVertex(std::span<const RawInfluence> pairs) {
  if (first.empty()) first.push_back(0);
  influences.insert(influences.end(), pairs.begin(), pairs.end());
  first.push_back(static_cast<std::uint32_t>(influences.size()));
}

PackedSkin packSkin(const RawInfluences& raw) {
  PackedSkin out;
  const std::size_t n = raw.vertexCount();
  out.vertices.resize(n);
  std::vector<RawInfluence> scratch;
  scratch.reserve(8);
  for (std::size_t v = 0; v < n; ++v) {
    bool dropped = false;
    const std::span<const RawInfluence> pairs(raw.influences.data() + raw.first[v], raw.first[v + 1] - raw.first[v]);
    PackedInfluences& dst = out.vertices[v];  // written in place: a returned copy stalls on store forwarding
    if (pairs.size() > static_cast<std::size_t>(kMaxInfluences) || !packFew(pairs, dst))
      dst = packInfluences(pairs, scratch, &dropped);
    if (dropped) ++out.over_limit;
    if (dst.count == 0) ++out.unweighted;
  }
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
