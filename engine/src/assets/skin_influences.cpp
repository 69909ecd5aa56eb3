#include "ossa/assets/skin_influences.hpp"

#include <algorithm>
#include <cmath>

namespace ossa {
namespace {

/// A vertex's few influences, sorted stably in place: insertion sort, which
/// neither allocates nor calls out (std::stable_sort takes a temporary buffer
/// from the heap on every call); std::stable_sort above 16 (a hostile file).
template <class T, class Less>
void smallStableSort(std::vector<T>& v, Less less) {
  if (v.size() > 16) {
    std::stable_sort(v.begin(), v.end(), less);
    return;
  }
  for (std::size_t i = 1; i < v.size(); ++i) {
    T x = v[i];
    std::size_t j = i;
    for (; j > 0 && less(x, v[j - 1]); --j) v[j] = v[j - 1];
    v[j] = x;
  }
}

bool usable(const RawInfluence& in) {
  return in.joint >= 0 && in.joint <= 65535 && in.weight > 0.0f && std::isfinite(in.weight);
}

}  // namespace

PackedInfluences packInfluences(std::span<const RawInfluence> in, std::vector<RawInfluence>& scratch, bool* dropped) {
  if (dropped) *dropped = false;
  scratch.clear();
  for (const RawInfluence& r : in)
    if (usable(r)) scratch.push_back(r);
  // Merge repeated joints: sort by joint (stable: the file's order among equals), then sum runs.
  smallStableSort(scratch, [](const RawInfluence& a, const RawInfluence& b) { return a.joint < b.joint; });
  std::size_t n = 0;
  for (const RawInfluence& r : scratch) {
    if (n > 0 && scratch[n - 1].joint == r.joint) scratch[n - 1].weight += r.weight;
    else scratch[n++] = r;
  }
  scratch.resize(n);
  smallStableSort(scratch, [](const RawInfluence& a, const RawInfluence& b) { return a.weight > b.weight; });
  if (scratch.size() > static_cast<std::size_t>(kMaxInfluences)) {
    if (dropped) *dropped = true;
    scratch.resize(kMaxInfluences);
  }
  float sum = 0.0f;
  for (const RawInfluence& r : scratch) sum += r.weight;
  PackedInfluences out;
  if (scratch.empty() || !(sum > 0.0f) || !std::isfinite(sum)) return out;
  out.count = static_cast<int>(scratch.size());
  for (std::size_t k = 0; k < scratch.size(); ++k) {
    out.joints[static_cast<int>(k)] = static_cast<std::uint16_t>(scratch[k].joint);
    out.weights[static_cast<int>(k)] = scratch[k].weight / sum;
  }
  return out;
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
    out.vertices[v] = packInfluences(pairs, scratch, &dropped);
    if (dropped) ++out.over_limit;
    if (out.vertices[v].count == 0) ++out.unweighted;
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
