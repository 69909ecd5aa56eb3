// Geometry: <mesh> primitives (triangles, polylist, polygons, tristrips,
// trifans) into indexed triangle meshes, one per material group, deduplicated
// by the (position, normal, texcoord) index tuple; concave-safe triangulation;
// angle-weighted smooth normals when the file has none.
#include "collada_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ossa::collada {

const MaterialBinding::Entry* MaterialBinding::find(std::string_view symbol) const {
  for (const Entry& e : entries)
    if (e.symbol == symbol) return &e;
  return nullptr;
}

MaterialBinding readBinding(Doc& doc, pugi::xml_node instance) {
  MaterialBinding b;
  for (pugi::xml_node im : instance.child("bind_material").child("technique_common").children("instance_material")) {
    MaterialBinding::Entry e;
    e.symbol = attr(im, "symbol").value();
    e.material = doc.byId(attr(im, "target").value());
    if (!e.material) doc.warn("instance_material '" + e.symbol + "' targets '" + attr(im, "target").value() +
                              "', which is not in the file; the default material is used");
    for (pugi::xml_node bvi : childrenNamed(im, "bind_vertex_input")) {
      if (std::strcmp(attr(bvi, "input_semantic").value(), "TEXCOORD") == 0) {
        e.texcoord_set = attr(bvi, "input_set").as_int(-1);
        break;
      }
    }
    b.entries.push_back(std::move(e));
  }
  return b;
}

void triangulatePolygon(const std::vector<vec3>& pts, std::vector<std::uint32_t>& out) {
  // Above this many vertices a polygon is fanned instead (see docs/collada.md).
  constexpr std::size_t kMaxEarClipVertices = 1000;
  const std::size_t n = pts.size();
  if (n < 3) return;
  if (n == 3) {
    out.insert(out.end(), {0u, 1u, 2u});
    return;
  }
  // Newell normal: follows the winding, robust for concave polygons.
  glm::dvec3 nrm(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 a(pts[i]), b(pts[(i + 1) % n]);
    nrm.x += (a.y - b.y) * (a.z + b.z);
    nrm.y += (a.z - b.z) * (a.x + b.x);
    nrm.z += (a.x - b.x) * (a.y + b.y);
  }
  double len = glm::length(nrm);
  if (!(len > 0.0)) {  // degenerate: a fan is as good as anything
    for (std::uint32_t i = 1; i + 1 < n; ++i) out.insert(out.end(), {0u, i, i + 1});
    return;
  }
  if (n > kMaxEarClipVertices) {  // ear clipping is quadratic or worse: bound the work on hostile input
    for (std::uint32_t i = 1; i + 1 < n; ++i) out.insert(out.end(), {0u, i, i + 1});
    return;
  }
  nrm /= len;
  glm::dvec3 u = std::abs(nrm.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  u = glm::normalize(u - nrm * glm::dot(u, nrm));
  glm::dvec3 v = glm::cross(nrm, u);
  std::vector<glm::dvec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {glm::dot(glm::dvec3(pts[i]), u), glm::dot(glm::dvec3(pts[i]), v)};
  // In the (u, v) basis with u x v = normal, the polygon winds counter-clockwise.
  auto cross = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); };
  std::vector<std::uint32_t> ring(n);
  for (std::uint32_t i = 0; i < n; ++i) ring[i] = i;
  std::size_t guard = 0, i = 0;
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::uint32_t ia = ring[(i + m - 1) % m], ib = ring[i % m], ic = ring[(i + 1) % m];
    glm::dvec2 a = p[ia], b = p[ib], c = p[ic];
    bool ear = cross(a, b, c) > 1e-12 * (1.0 + glm::dot(b - a, b - a));
    if (ear) {
      for (std::size_t k = 0; k < m && ear; ++k) {
        std::uint32_t q = ring[k];
        if (q == ia || q == ib || q == ic) continue;
        glm::dvec2 s = p[q];
        if (s == a || s == b || s == c) continue;
        if (cross(a, b, s) >= 0 && cross(b, c, s) >= 0 && cross(c, a, s) >= 0) ear = false;
      }
    }
    if (ear || guard > m) {  // after a full fruitless lap, clip anyway (self-intersecting input)
      out.insert(out.end(), {ia, ib, ic});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % m));
      guard = 0;
      if (i >= ring.size()) i = 0;
    } else {
      ++guard;
      i = (i + 1) % m;
    }
  }
  out.insert(out.end(), {ring[0], ring[1], ring[2]});
}

namespace {

constexpr std::uint32_t kNone = 0xffffffffu;

struct Input {
  std::string_view semantic;
  const Source* source = nullptr;
  std::size_t offset = 0;
  int set = -1;
};

struct PartBuilder {
  GeometryPart part;
  bool has_normals = true;
  bool has_uvs = false;
};

/// Deduplication of output vertices by their (position, normal, texcoord)
/// index tuple, for all parts of one geometry: a chain per POSITION index
/// (most positions have one or two tuples, e.g. at UV seams), so a lookup is an
/// array access and a short walk, with no hashing and no allocation per vertex.
class VertexDedupe {
public:
  explicit VertexDedupe(std::size_t positions) : head_(positions, kNone) {}
  void reserve(std::size_t vertices) { nodes_.reserve(nodes_.size() + vertices); }

  /// The part-local vertex for the tuple, or kNone (then call `add`).
  std::uint32_t find(std::uint32_t part, std::uint32_t p, std::uint32_t n, std::uint32_t t) const {
    for (std::uint32_t i = head_[p]; i != kNone; i = nodes_[i].next) {
      const Node& e = nodes_[i];
      if (e.n == n && e.t == t && e.part == part) return e.vertex;
    }
    return kNone;
  }
  void add(std::uint32_t part, std::uint32_t p, std::uint32_t n, std::uint32_t t, std::uint32_t vertex) {
    nodes_.push_back({n, t, part, vertex, head_[p]});
    head_[p] = static_cast<std::uint32_t>(nodes_.size() - 1);
  }

private:
  struct Node {
    std::uint32_t n, t, part, vertex, next;
  };
  std::vector<std::uint32_t> head_;
  std::vector<Node> nodes_;
};

void generateNormals(MeshData& m) {
  // Angle-weighted, smooth across vertices sharing a POSITION source index.
  std::uint32_t maxSrc = 0;
  for (std::uint32_t s : m.source_index) maxSrc = std::max(maxSrc, s);
  std::vector<vec3> acc(m.positions.empty() ? 0 : maxSrc + 1, vec3(0.0f));
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    std::uint32_t i[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
    vec3 p[3] = {m.positions[i[0]], m.positions[i[1]], m.positions[i[2]]};
    vec3 fn = glm::cross(p[1] - p[0], p[2] - p[0]);
    float fl = glm::length(fn);
    if (!(fl > 0.0f)) continue;
    fn /= fl;
    for (int k = 0; k < 3; ++k) {
      vec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      float l1 = glm::length(e1), l2 = glm::length(e2);
      if (!(l1 > 0.0f && l2 > 0.0f)) continue;
      float c = std::clamp(glm::dot(e1, e2) / (l1 * l2), -1.0f, 1.0f);
      acc[m.source_index[i[k]]] += fn * std::acos(c);
    }
  }
  m.normals.resize(m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    vec3 a = acc[m.source_index[v]];
    float l = glm::length(a);
    m.normals[v] = l > 0.0f ? a / l : vec3(0.0f, 1.0f, 0.0f);
  }
}

}  // namespace

void smoothNormals(MeshData& m) { generateNormals(m); }

Result<std::vector<GeometryPart>> buildGeometry(Doc& doc, pugi::xml_node geometry, const MaterialBinding& binding) {
  std::vector<GeometryPart> result;
  pugi::xml_node mesh = geometry.child("mesh");
  if (!mesh) {
    std::string kind = geometry.first_child() ? geometry.first_child().name() : "nothing";
    doc.warn("geometry '" + std::string(attr(geometry, "id").value()) + "' holds <" + kind +
             ">, which is not supported (only <mesh>); it is skipped");
    return result;
  }
  std::string geomName = attr(geometry, "name").value();
  if (geomName.empty()) geomName = attr(geometry, "id").value();

  // <vertices>: its inputs are used wherever a primitive says VERTEX.
  pugi::xml_node vertices = mesh.child("vertices");
  if (!vertices) return doc.error(mesh, Errc::invalid_data, "the <mesh> has no <vertices>");
  std::vector<Input> vertexInputs;
  const Source* positions = nullptr;
  for (pugi::xml_node in : childrenNamed(vertices, "input")) {
    Input vi;
    vi.semantic = attr(in, "semantic").value();
    if (vi.semantic != "POSITION" && vi.semantic != "NORMAL" && vi.semantic != "TEXCOORD") continue;
    auto s = getSource(doc, in, attr(in, "source").value(), vi.semantic == "TEXCOORD" ? 2 : 3);
    if (!s) return s.error();
    vi.source = *s;
    vi.set = attr(in, "set").as_int(-1);
    if (vi.semantic == "POSITION") positions = vi.source;
    vertexInputs.push_back(vi);
  }
  if (!positions) return doc.error(vertices, Errc::invalid_data, "<vertices> has no POSITION input");
  const std::int64_t maxCount = static_cast<std::int64_t>(doc.buffer.size());

  std::vector<PartBuilder> parts;
  VertexDedupe dedupe(positions->count);
  auto partFor = [&](std::string_view symbol) -> PartBuilder& {
    for (PartBuilder& pb : parts)
      if (pb.part.symbol == symbol) return pb;
    parts.emplace_back();
    parts.back().part.symbol = std::string(symbol);
    return parts.back();
  };

  std::vector<std::int64_t> idx, vcount;
  std::vector<vec3> polyPts;
  std::vector<std::uint32_t> polyTris, corners;

  for (pugi::xml_node prim : mesh.children()) {
    std::string_view kind = prim.name();
    const bool isTriangles = kind == "triangles", isPolylist = kind == "polylist", isPolygons = kind == "polygons",
               isStrips = kind == "tristrips", isFans = kind == "trifans";
    if (!(isTriangles || isPolylist || isPolygons || isStrips || isFans)) {
      if (kind == "lines" || kind == "linestrips")
        doc.warn("geometry '" + geomName + "': <" + std::string(kind) + "> primitives are not drawn; skipped");
      continue;
    }
    auto count = countAttr(doc, prim, "count", -1, maxCount);
    if (!count) return count.error();

    // Inputs.
    const char* symbol = attr(prim, "material").value();
    const MaterialBinding::Entry* bound = binding.find(symbol);
    int wantSet = bound ? bound->texcoord_set : -1;
    Input pos, nrm, tex;
    std::size_t stride = 0;
    std::vector<Input> texInputs;
    for (pugi::xml_node in : childrenNamed(prim, "input")) {
      auto off = countAttr(doc, in, "offset", 0, 1 << 20);
      if (!off) return off.error();
      stride = std::max<std::size_t>(stride, static_cast<std::size_t>(*off) + 1);
      std::string_view sem = attr(in, "semantic").value();
      if (sem == "VERTEX") {
        if (doc.byId(attr(in, "source").value()) != vertices)
          return doc.error(in, Errc::not_found,
                           std::string("VERTEX input source '") + attr(in, "source").value() + "' is not this mesh's <vertices>");
        for (const Input& vi : vertexInputs) {
          Input x = vi;
          x.offset = static_cast<std::size_t>(*off);
          if (vi.semantic == "POSITION") pos = x;
          else if (vi.semantic == "NORMAL" && !nrm.source) nrm = x;
          else if (vi.semantic == "TEXCOORD") texInputs.push_back(x);
        }
      } else if (sem == "NORMAL" || sem == "TEXCOORD") {
        auto s = getSource(doc, in, attr(in, "source").value(), sem == "TEXCOORD" ? 2 : 3);
        if (!s) return s.error();
        Input x{sem, *s, static_cast<std::size_t>(*off), attr(in, "set").as_int(-1)};
        if (sem == "NORMAL") {
          if (!nrm.source) nrm = x;
        } else {
          texInputs.push_back(x);
        }
      }
    }
    if (!pos.source) return doc.error(prim, Errc::invalid_data, "the primitive has no VERTEX input");
    for (const Input& t : texInputs)
      if (wantSet >= 0 && t.set == wantSet) tex = t;
    if (!tex.source && !texInputs.empty()) tex = texInputs.front();

    PartBuilder& pb = partFor(symbol);
    MeshData& m = pb.part.mesh;
    if (m.name.empty()) m.name = geomName;
    m.source_positions = static_cast<std::uint32_t>(positions->count);
    if (!nrm.source) pb.has_normals = false;
    if (tex.source) pb.has_uvs = true;

    const std::uint32_t partIndex = static_cast<std::uint32_t>(&pb - parts.data());
    // Unique vertices are at most the corners, and about the largest source
    // (positions, or texcoords split at UV seams): reserve that once.
    const std::size_t sourceMax = std::max({positions->count, nrm.source ? nrm.source->count : 0, tex.source ? tex.source->count : 0});
    auto reserveVertices = [&](std::size_t cornerCount) {
      const std::size_t more = std::min(cornerCount, sourceMax);
      if (m.positions.capacity() - m.positions.size() >= more) return;
      const std::size_t want = m.positions.size() + more;
      m.positions.reserve(want);
      m.normals.reserve(want);
      m.source_index.reserve(want);
      if (tex.source) m.uvs.reserve(want);
      dedupe.reserve(more);
    };

    auto rangeError = [&](pugi::xml_node pnode, const Input& in, std::int64_t v) {
      return doc.error(pnode, Errc::invalid_data,
                       "index " + std::to_string(v) + " of the " + std::string(in.semantic) + " input is out of range (the source has " +
                           std::to_string(in.source->count) + " elements)");
    };
    // Checks and emits one corner; returns the vertex index.
    auto corner = [&](pugi::xml_node pnode, const std::int64_t* c, std::uint32_t& outIndex) -> Status {
      const std::int64_t vp = c[pos.offset];
      if (vp < 0 || static_cast<std::uint64_t>(vp) >= pos.source->count) return rangeError(pnode, pos, vp);
      std::uint32_t kn = kNone, kt = kNone;
      if (nrm.source) {
        const std::int64_t v = c[nrm.offset];
        if (v < 0 || static_cast<std::uint64_t>(v) >= nrm.source->count) return rangeError(pnode, nrm, v);
        kn = static_cast<std::uint32_t>(v);
      }
      if (tex.source) {
        const std::int64_t v = c[tex.offset];
        if (v < 0 || static_cast<std::uint64_t>(v) >= tex.source->count) return rangeError(pnode, tex, v);
        kt = static_cast<std::uint32_t>(v);
      }
      const auto kp = static_cast<std::uint32_t>(vp);
      std::uint32_t vertex = dedupe.find(partIndex, kp, kn, kt);
      if (vertex == kNone) {
        vertex = static_cast<std::uint32_t>(m.positions.size());
        dedupe.add(partIndex, kp, kn, kt, vertex);
        m.positions.push_back(doc.position(vec3(pos.source->at(kp, 0), pos.source->at(kp, 1), pos.source->at(kp, 2))));
        m.source_index.push_back(kp);
        if (nrm.source) {
          vec3 n = doc.direction(vec3(nrm.source->at(kn, 0), nrm.source->at(kn, 1), nrm.source->at(kn, 2)));
          float l = glm::length(n);
          m.normals.push_back(l > 0.0f ? n / l : vec3(0.0f, 1.0f, 0.0f));
        } else {
          m.normals.push_back(vec3(0.0f));
        }
        if (tex.source) m.uvs.push_back(vec2(tex.source->at(kt, 0), 1.0f - tex.source->at(kt, 1)));
        else m.uvs.push_back(vec2(0.0f));
      }
      outIndex = vertex;
      return {};
    };

    // Emits a polygon given as `n` consecutive index groups starting at c.
    auto polygon = [&](pugi::xml_node pnode, const std::int64_t* c, std::size_t n) -> Status {
      if (n < 3) return {};
      corners.resize(n);
      for (std::size_t i = 0; i < n; ++i) OSSA_TRY(corner(pnode, c + i * stride, corners[i]));
      if (n == 3) {
        m.indices.insert(m.indices.end(), corners.begin(), corners.end());
        return {};
      }
      if (n > 1000) doc.warn("geometry '" + geomName + "': polygons of more than 1000 vertices are triangulated as fans");
      polyPts.resize(n);
      for (std::size_t i = 0; i < n; ++i) polyPts[i] = m.positions[corners[i]];
      polyTris.clear();
      triangulatePolygon(polyPts, polyTris);
      for (std::uint32_t t : polyTris) m.indices.push_back(corners[t]);
      return {};
    };

    // "<p> holds N indices, not a multiple of the K inputs per vertex".
    auto notMultiple = [&](pugi::xml_node pnode, std::size_t total) {
      return doc.error(pnode, Errc::invalid_data,
                       "<p> holds " + std::to_string(total) + " indices, not a multiple of the " + std::to_string(stride) +
                           " inputs per vertex");
    };
    // A primitive without inputs: the same message, with the <p>'s size.
    auto noInputs = [&](pugi::xml_node pnode, IntReader& reader) -> Error {
      auto total = reader.total();
      if (!total) return total.error();
      return notMultiple(pnode, *total);
    };
    // A whole <p> into idx (polygons, strips: one <p> per polygon or strip).
    auto readP = [&](pugi::xml_node pnode) -> Status {
      OSSA_TRY(parseInts(doc, pnode, -1, idx));
      if (stride == 0 || idx.size() % stride != 0) return notMultiple(pnode, idx.size());
      return {};
    };

    if (isTriangles) {
      pugi::xml_node pnode = prim.child("p");
      if (!pnode) {
        if (*count > 0) return doc.error(prim, Errc::invalid_data, "<triangles count=" + std::to_string(*count) + "> has no <p>");
        continue;
      }
      // The indices stream from the text straight into the vertex table, one
      // triangle at a time; the totals are checked at the end.
      IntReader reader(doc, pnode);
      if (stride == 0) return noInputs(pnode, reader);
      const std::size_t group = 3 * stride;
      const std::size_t maxTriangles = reader.maxRemaining() / group;
      const std::size_t expectTriangles = *count >= 0 ? std::min(static_cast<std::size_t>(*count), maxTriangles) : maxTriangles;
      m.indices.reserve(m.indices.size() + 3 * expectTriangles);
      reserveVertices(3 * expectTriangles);
      idx.resize(group);
      std::size_t got = group;
      while (got == group) {
        OSSA_TRY(reader.read(idx.data(), group, got));
        if (got == group) OSSA_TRY(polygon(pnode, idx.data(), 3));
      }
      const std::size_t total = reader.consumed();
      if (total % stride != 0) return notMultiple(pnode, total);
      if (*count >= 0 && total != static_cast<std::size_t>(*count) * group)
        return doc.error(pnode, Errc::invalid_data,
                         "<p> holds " + std::to_string(total) + " indices but count=" + std::to_string(*count) + " triangles with " +
                             std::to_string(stride) + " inputs need " + std::to_string(static_cast<std::size_t>(*count) * group));
    } else if (isPolylist) {
      pugi::xml_node vc = prim.child("vcount");
      pugi::xml_node pnode = prim.child("p");
      if (*count > 0 && !vc) return doc.error(prim, Errc::invalid_data, "<polylist> has no <vcount>");
      if (!pnode) {
        if (*count > 0) return doc.error(prim, Errc::invalid_data, "<polylist> has no <p>");
        continue;
      }
      OSSA_TRY(parseInts(doc, vc, *count, vcount));
      IntReader reader(doc, pnode);
      if (stride == 0) return noInputs(pnode, reader);
      const std::size_t maxCorners = reader.maxRemaining() / stride;
      std::uint64_t sum = 0, triangles = 0;
      for (std::int64_t v : vcount) {
        if (v < 0) return doc.error(vc, Errc::invalid_data, "negative vertex count " + std::to_string(v) + " in <vcount>");
        sum += static_cast<std::uint64_t>(v);
        triangles += v >= 3 ? static_cast<std::uint64_t>(v - 2) : 0;
        if (sum > maxCorners) break;
      }
      // "<vcount> sums to S vertices (S*K indices) but <p> holds N indices".
      auto sumMismatch = [&]() -> Error {
        auto total = reader.total();
        if (!total) return total.error();
        if (*total % stride != 0) return notMultiple(pnode, *total);
        return doc.error(pnode, Errc::invalid_data,
                         "<vcount> sums to " + std::to_string(sum) + " vertices (" + std::to_string(sum * stride) +
                             " indices) but <p> holds " + std::to_string(*total) + " indices");
      };
      if (sum > maxCorners) return sumMismatch();
      m.indices.reserve(m.indices.size() + 3 * triangles);
      reserveVertices(sum);
      for (std::int64_t v : vcount) {
        const std::size_t want = static_cast<std::size_t>(v) * stride;
        if (idx.size() < want) idx.resize(want);
        std::size_t got = 0;
        OSSA_TRY(reader.read(idx.data(), want, got));
        if (got != want) return sumMismatch();
        OSSA_TRY(polygon(pnode, idx.data(), static_cast<std::size_t>(v)));
      }
      std::size_t extra = 0;
      std::int64_t probe = 0;
      OSSA_TRY(reader.read(&probe, 1, extra));
      if (extra != 0) return sumMismatch();
    } else if (isPolygons) {
      std::size_t holes = 0;
      for (pugi::xml_node c : prim.children()) {
        std::string_view cn = c.name();
        pugi::xml_node pnode;
        if (cn == "p") pnode = c;
        else if (cn == "ph") {
          pnode = c.child("p");
          for (pugi::xml_node h : childrenNamed(c, "h")) { (void)h; ++holes; }
          if (!pnode) return doc.error(c, Errc::invalid_data, "<ph> has no <p>");
        } else continue;
        OSSA_TRY(readP(pnode));
        OSSA_TRY(polygon(pnode, idx.data(), idx.size() / stride));
      }
      if (holes > 0)
        doc.warn("geometry '" + geomName + "': " + std::to_string(holes) +
                 " polygon holes (<ph>/<h>) are not cut; the outer rings are used");
    } else {  // tristrips / trifans
      for (pugi::xml_node pnode : childrenNamed(prim, "p")) {
        OSSA_TRY(readP(pnode));
        std::size_t n = idx.size() / stride;
        if (n < 3) continue;
        corners.resize(n);
        for (std::size_t i = 0; i < n; ++i) OSSA_TRY(corner(pnode, idx.data() + i * stride, corners[i]));
        for (std::size_t i = 2; i < n; ++i) {
          std::uint32_t a, b, c;
          if (isFans) {
            a = corners[0]; b = corners[i - 1]; c = corners[i];
          } else if (i % 2 == 0) {
            a = corners[i - 2]; b = corners[i - 1]; c = corners[i];
          } else {
            a = corners[i - 1]; b = corners[i - 2]; c = corners[i];
          }
          if (a == b || b == c || a == c) continue;  // degenerate strip joints
          m.indices.insert(m.indices.end(), {a, b, c});
        }
      }
    }
  }

  for (PartBuilder& pb : parts) {
    MeshData& m = pb.part.mesh;
    if (m.indices.empty()) continue;
    if (!pb.has_normals) generateNormals(m);
    if (!pb.has_uvs) m.uvs.clear();  // empty when no primitive had texcoords
    if (parts.size() > 1 && !pb.part.symbol.empty()) m.name = geomName + "/" + pb.part.symbol;
    result.push_back(std::move(pb.part));
  }
  return result;
}

}  // namespace ossa::collada
