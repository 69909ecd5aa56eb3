#include "ossa/assets/mesh_builder.hpp"

#include <algorithm>
#include <cmath>

namespace ossa {

MeshBuilder::MeshBuilder(const MeshSources& sources) : src_(sources), head_(sources.positions.count, kNoIndex) {}

std::uint32_t MeshBuilder::part(std::string_view key) {
  for (std::size_t i = 0; i < parts_.size(); ++i)
    if (parts_[i].built.key == key) return static_cast<std::uint32_t>(i);
  parts_.emplace_back();
  parts_.back().built.key = std::string(key);
  parts_.back().built.mesh.source_positions = static_cast<std::uint32_t>(src_.positions.count);
  return static_cast<std::uint32_t>(parts_.size() - 1);
}

void MeshBuilder::useAttributes(const FloatView& normals, const FloatView& uvs, const FloatView& colors) {
  auto same = [](const FloatView& a, const FloatView& b) {
    return a.data == b.data && a.count == b.count && a.stride == b.stride && a.width == b.width;
  };
  if (same(normals, src_.normals) && same(uvs, src_.uvs) && same(colors, src_.colors)) return;
  src_.normals = normals;
  src_.uvs = uvs;
  src_.colors = colors;
  ++set_;
}

void MeshBuilder::reserve(std::uint32_t part, std::size_t corners, std::size_t triangles) {
  // Unique vertices are at most the corners, and about the largest source
  // (positions, or texcoords split at UV seams): reserve that once.
  const std::size_t sourceMax = std::max({src_.positions.count, src_.normals.count, src_.uvs.count, src_.colors.count});
  const std::size_t more = std::min(corners, sourceMax);
  MeshData& m = parts_[part].built.mesh;
  if (triangles > 0) m.indices.reserve(m.indices.size() + 3 * triangles);
  if (m.positions.capacity() - m.positions.size() >= more) return;
  const std::size_t want = m.positions.size() + more;
  m.positions.reserve(want);
  m.normals.reserve(want);
  m.source_index.reserve(want);
  if (src_.uvs.count > 0) m.uvs.reserve(want);
  if (src_.colors.count > 0) m.colors.reserve(want);
  nodes_.reserve(nodes_.size() + more);
}

CornerAttribute MeshBuilder::badAttribute(const Corner& c) const {
  if (c.position >= src_.positions.count) return CornerAttribute::position;
  if (c.normal != kNoIndex && c.normal >= src_.normals.count) return CornerAttribute::normal;
  if (c.uv != kNoIndex && c.uv >= src_.uvs.count) return CornerAttribute::uv;
  if (c.color != kNoIndex && c.color >= src_.colors.count) return CornerAttribute::color;
  return CornerAttribute::none;
}

std::size_t MeshBuilder::sourceCount(CornerAttribute a) const {
  switch (a) {
    case CornerAttribute::position: return src_.positions.count;
    case CornerAttribute::normal: return src_.normals.count;
    case CornerAttribute::uv: return src_.uvs.count;
    case CornerAttribute::color: return src_.colors.count;
    case CornerAttribute::none: break;
  }
  return 0;
}

std::uint32_t MeshBuilder::emit(std::uint32_t part, const Corner& c) {
  if (badAttribute(c) != CornerAttribute::none) return kNoIndex;
  Part& pt = parts_[part];
  MeshData& m = pt.built.mesh;
  const auto vertex = static_cast<std::uint32_t>(m.positions.size());
  nodes_.push_back({c.normal, c.uv, c.color, c.influence, part, set_, vertex, head_[c.position]});
  head_[c.position] = static_cast<std::uint32_t>(nodes_.size() - 1);

  const FloatView& p = src_.positions;
  m.positions.push_back(vec3(src_.position_transform * vec4(p.at(c.position, 0), p.at(c.position, 1), p.at(c.position, 2), 1.0f)));
  m.source_index.push_back(c.position);
  std::vector<std::uint32_t>& inf = pt.built.influence_index;
  if (c.influence != kNoIndex && inf.empty()) inf = m.source_index;  // the first explicit one: back-fill
  if (!inf.empty()) {
    if (inf.size() == m.source_index.size()) inf.back() = c.influence != kNoIndex ? c.influence : c.position;
    else inf.push_back(c.influence != kNoIndex ? c.influence : c.position);
  }
  if (c.normal != kNoIndex) {
    const FloatView& nv = src_.normals;
    const vec3 n = src_.normal_transform * vec3(nv.at(c.normal, 0), nv.at(c.normal, 1), nv.at(c.normal, 2));
    const float l = glm::length(n);
    m.normals.push_back(l > 0.0f && std::isfinite(l) ? n / l : vec3(0.0f, 1.0f, 0.0f));
  } else {
    pt.has_normals = false;
    m.normals.push_back(vec3(0.0f));
  }
  // uvs and colours are kept only once some corner of the part has one (earlier vertices back-filled).
  if (c.uv != kNoIndex) {
    if (!pt.has_uvs) m.uvs.resize(vertex, vec2(0.0f));
    pt.has_uvs = true;
    const float u = src_.uvs.at(c.uv, 0), v = src_.uvs.at(c.uv, 1);
    m.uvs.push_back(vec2(u, src_.flip_v ? 1.0f - v : v));
  } else if (pt.has_uvs) {
    m.uvs.push_back(vec2(0.0f));
  }
  if (c.color != kNoIndex) {
    if (!pt.has_colors) m.colors.resize(vertex, vec4(1.0f));
    pt.has_colors = true;
    const FloatView& cv = src_.colors;
    m.colors.push_back(vec4(cv.at(c.color, 0), cv.at(c.color, 1), cv.at(c.color, 2), cv.width >= 4 ? cv.at(c.color, 3) : 1.0f));
  } else if (pt.has_colors) {
    m.colors.push_back(vec4(1.0f));
  }
  return vertex;
}

void MeshBuilder::addTriangle(std::uint32_t part, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  parts_[part].built.mesh.indices.insert(parts_[part].built.mesh.indices.end(), {a, b, c});
}

void MeshBuilder::addPolygon(std::uint32_t part, std::span<const std::uint32_t> vertices) {
  const std::size_t n = vertices.size();
  if (n < 3) return;
  MeshData& m = parts_[part].built.mesh;
  if (n == 3) {
    m.indices.insert(m.indices.end(), vertices.begin(), vertices.end());
    return;
  }
  scratch_points_.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch_points_[i] = m.positions[vertices[i]];
  scratch_tris_.clear();
  triangulator_.polygon(scratch_points_, scratch_tris_);
  for (std::uint32_t t : scratch_tris_) m.indices.push_back(vertices[t]);
}

bool MeshBuilder::addPolygonWithHoles(std::uint32_t part, std::span<const std::uint32_t> vertices,
                                      std::span<const std::uint32_t> ring_sizes) {
  MeshData& m = parts_[part].built.mesh;
  scratch_points_.resize(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) scratch_points_[i] = m.positions[vertices[i]];
  scratch_tris_.clear();
  const bool cut = triangulator_.polygonWithHoles(scratch_points_, ring_sizes, scratch_tris_);
  for (std::uint32_t t : scratch_tris_) m.indices.push_back(vertices[t]);
  return cut;
}

void MeshBuilder::addStrip(std::uint32_t part, std::span<const std::uint32_t> v) {
  for (std::size_t i = 2; i < v.size(); ++i) {
    const std::uint32_t a = i % 2 == 0 ? v[i - 2] : v[i - 1], b = i % 2 == 0 ? v[i - 1] : v[i - 2], c = v[i];
    if (a == b || b == c || a == c) continue;  // degenerate strip joints
    addTriangle(part, a, b, c);
  }
}

void MeshBuilder::addFan(std::uint32_t part, std::span<const std::uint32_t> v) {
  for (std::size_t i = 2; i < v.size(); ++i) {
    const std::uint32_t a = v[0], b = v[i - 1], c = v[i];
    if (a == b || b == c || a == c) continue;
    addTriangle(part, a, b, c);
  }
}

std::size_t MeshBuilder::triangleCount(std::uint32_t part) const { return parts_[part].built.mesh.indices.size() / 3; }

std::vector<BuiltMesh> MeshBuilder::finish(std::string_view name) {
  std::vector<BuiltMesh> out;
  for (Part& pt : parts_) {
    MeshData& m = pt.built.mesh;
    if (m.indices.empty()) continue;
    m.name = parts_.size() > 1 && !pt.built.key.empty() ? std::string(name) + "/" + pt.built.key : std::string(name);
    if (!pt.has_normals) smoothNormals(m);
    if (!pt.has_uvs) m.uvs.clear();
    if (!pt.has_colors) m.colors.clear();
    out.push_back(std::move(pt.built));
  }
  parts_.clear();
  nodes_.clear();
  std::fill(head_.begin(), head_.end(), kNoIndex);
  return out;
}

void smoothNormals(MeshData& m) {
  // Angle-weighted, smooth across vertices sharing a POSITION source index.
  std::uint32_t maxSrc = 0;
  for (std::uint32_t s : m.source_index) maxSrc = std::max(maxSrc, s);
  std::vector<vec3> acc(m.positions.empty() ? 0 : maxSrc + 1, vec3(0.0f));
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
    const vec3 p[3] = {m.positions[i[0]], m.positions[i[1]], m.positions[i[2]]};
    vec3 fn = glm::cross(p[1] - p[0], p[2] - p[0]);
    const float fl = glm::length(fn);
    if (!(fl > 0.0f)) continue;
    fn /= fl;
    for (int k = 0; k < 3; ++k) {
      const vec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const float l1 = glm::length(e1), l2 = glm::length(e2);
      if (!(l1 > 0.0f && l2 > 0.0f)) continue;
      const float c = std::clamp(glm::dot(e1, e2) / (l1 * l2), -1.0f, 1.0f);
      acc[m.source_index[i[k]]] += fn * std::acos(c);
    }
  }
  m.normals.resize(m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const vec3 a = acc[m.source_index[v]];
    const float l = glm::length(a);
    m.normals[v] = l > 0.0f ? a / l : vec3(0.0f, 1.0f, 0.0f);
  }
}

Status MeshBudget::add(std::uint64_t vertices, std::uint64_t triangles) {
  vertices_ += vertices;
  triangles_ += triangles;
  if (vertices_ + triangles_ > kMaxVerticesAndTriangles)
    return makeError(Errc::invalid_data, "the scene instantiates more than " + std::to_string(kMaxVerticesAndTriangles) +
                                             " vertices and triangles in all");
  if (limits_.max_vertices > 0 && vertices_ > limits_.max_vertices)
    return limitError("vertices (so far)", vertices_, "max_vertices", limits_.max_vertices);
  if (limits_.max_triangles > 0 && triangles_ > limits_.max_triangles)
    return limitError("triangles (so far)", triangles_, "max_triangles", limits_.max_triangles);
  return {};
}

}  // namespace ossa
