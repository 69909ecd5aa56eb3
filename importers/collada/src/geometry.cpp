// Geometry: <mesh> primitives (triangles, polylist, polygons with holes,
// tristrips, trifans) read into the shared MeshBuilder (engine/assets), which
// deduplicates the (position, normal, texcoord, colour) index tuples into vertices,
// one mesh per material group, triangulates polygons and generates smooth
// normals when the file has none. Here: reading inputs and <p> index lists,
// and the COLLADA wording of errors.
#include "collada_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "ossa/assets/mesh_builder.hpp"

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
    const std::string_view target = attrValue(im, "target");
    e.material = doc.byId(target);
    if (!e.material && !target.starts_with('#')) {  // "materials.dae#mat": an external document's
      auto m = resolveUrl(doc, im, target);
      if (m) e.material = *m;
      else doc.warn("instance_material '" + e.symbol + "': " + m.error().message + "; the default material is used");
    } else if (!e.material) {
      doc.warn("instance_material '" + e.symbol + "' targets '" + std::string(target) +
               "', which is not in the file; the default material is used");
    }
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

namespace {

struct Input {
  std::string_view semantic;
  const Source* source = nullptr;
  std::size_t offset = 0;
  int set = -1;
};

/// The <vertices> of a <mesh>: the inputs a primitive's VERTEX stands for.
struct VertexInputs {
  pugi::xml_node node;
  std::vector<Input> inputs;
  const Source* positions = nullptr;
};

/// What one primitive reads: its inputs and the index groups' stride.
struct PrimitiveInputs {
  Input pos, nrm, tex, col;
  std::size_t stride = 0;
};

/// Index scratch shared by the primitives of a geometry (no allocation per polygon).
struct Scratch {
  std::vector<std::int64_t> idx, vcount;
  std::vector<std::uint32_t> corners, rings;
  std::vector<std::uint8_t> bad_position;  ///< per position: 1 when NaN or infinite (empty: none is)
  std::size_t dropped = 0;                 ///< faces dropped for using one
};

FloatView viewOf(const Source* s, std::size_t width) {
  if (!s || s->count == 0) return {};
  return {s->floats.data() + s->offset, s->count, s->stride, width};
}

/// The vertex attributes read besides POSITION.
bool isAttribute(std::string_view semantic) { return semantic == "NORMAL" || semantic == "TEXCOORD" || semantic == "COLOR"; }

/// A colour source's view: RGB, or RGBA when its elements have a fourth value.
FloatView colorView(const Source* s) { return viewOf(s, s && s->stride >= 4 ? 4 : 3); }

/// A NORMAL, TEXCOORD or COLOR source, or nullptr (with a warning) when it holds NaN or infinite values.
Result<const Source*> attributeSource(Doc& doc, pugi::xml_node in, std::string_view semantic) {
  auto s = getSource(doc, in, attrValue(in, "source"), semantic == "TEXCOORD" ? 2 : 3, true);
  if (!s || !(*s)->nonfinite.at) return s;
  doc.warn("source '" + std::string(attrValue((*s)->node, "id")) + "' holds NaN or infinite values (" + (*s)->nonfinite.text +
           ", line " + std::to_string(doc.lineOfPointer((*s)->nonfinite.at)) + "); its " + std::string(semantic) +
           " input is dropped");
  return static_cast<const Source*>(nullptr);
}

Result<VertexInputs> readVertices(Doc& doc, pugi::xml_node node) {
  VertexInputs v;
  v.node = node;
  for (pugi::xml_node in : childrenNamed(v.node, "input")) {
    Input vi;
    vi.semantic = attr(in, "semantic").value();
    if (vi.semantic != "POSITION" && !isAttribute(vi.semantic)) continue;
    auto s = vi.semantic == "POSITION" ? positionSource(doc, in) : attributeSource(doc, in, vi.semantic);
    if (!s) return s.error();
    if (!*s) continue;
    vi.source = *s;
    vi.set = attr(in, "set").as_int(-1);
    if (vi.semantic == "POSITION") v.positions = vi.source;
    v.inputs.push_back(vi);
  }
  if (!v.positions) return doc.error(v.node, Errc::invalid_data, "<vertices> has no POSITION input");
  return v;
}

/// "VERTEX input source '#x' is not the enclosing mesh's <vertices>; ..."
void warnForeignVertices(Doc& doc, pugi::xml_node in) {
  doc.warn(std::string("VERTEX input source '") + attrValue(in, "source") + "' is not the enclosing mesh's <vertices>; it is resolved by id");
}

/// The <vertices> a mesh's primitives use: the one its first primitive's VERTEX
/// input names (resolved by id, with a warning, when it is not the mesh's own),
/// else the mesh's own.
Result<pugi::xml_node> meshVertices(Doc& doc, pugi::xml_node mesh) {
  pugi::xml_node own = mesh.child("vertices"), in;
  for (pugi::xml_node prim = mesh.first_child(); prim && !in; prim = prim.next_sibling())
    for (pugi::xml_node i : childrenNamed(prim, "input"))
      if (std::string_view(attrValue(i, "semantic")) == "VERTEX") {
        in = i;
        break;
      }
  pugi::xml_node v = in ? doc.byId(attrValue(in, "source")) : pugi::xml_node();
  if (v && v != own && nameIs(v.name(), "vertices")) {
    warnForeignVertices(doc, in);
    return v;
  }
  if (!own) return doc.error(mesh, Errc::invalid_data, "the <mesh> has no <vertices>");
  return own;
}


/// The <vertices> a VERTEX input names when it is not the mesh's own: resolved
/// by id, with a warning; it must read the same positions.
Result<VertexInputs> foreignVertices(Doc& doc, pugi::xml_node in, const VertexInputs& own) {
  const char* url = attrValue(in, "source");
  pugi::xml_node node = doc.byId(url);
  if (!node || !nameIs(node.name(), "vertices"))
    return doc.error(in, Errc::not_found, std::string("VERTEX input source '") + url + "' names no <vertices> in the file");
  auto other = readVertices(doc, node);
  if (!other) return other.error();
  if (other->positions != own.positions)
    return doc.error(in, Errc::unsupported,
                     std::string("VERTEX input source '") + url + "' is another mesh's <vertices> with other positions");
  warnForeignVertices(doc, in);
  return other;
}

/// The inputs of a primitive; VERTEX expands to the <vertices> inputs. The
/// TEXCOORD set is the one the material binding asks for, else the first.
Result<PrimitiveInputs> readInputs(Doc& doc, pugi::xml_node prim, const VertexInputs& vertices, int wantSet) {
  PrimitiveInputs r;
  std::vector<Input> texInputs;
  VertexInputs foreign;
  for (pugi::xml_node in : childrenNamed(prim, "input")) {
    auto off = countAttr(doc, in, "offset", 0, 1 << 20);
    if (!off) return off.error();
    const auto offset = static_cast<std::size_t>(*off);
    r.stride = std::max(r.stride, offset + 1);
    std::string_view sem = attr(in, "semantic").value();
    if (sem == "VERTEX") {
      const VertexInputs* v = &vertices;
      if (doc.byId(attrValue(in, "source")) != vertices.node) {
        auto other = foreignVertices(doc, in, vertices);
        if (!other) return other.error();
        foreign = std::move(*other);
        v = &foreign;
      }
      for (const Input& vi : v->inputs) {
        Input x = vi;
        x.offset = offset;
        if (vi.semantic == "POSITION") r.pos = x;
        else if (vi.semantic == "NORMAL" && !r.nrm.source) r.nrm = x;
        else if (vi.semantic == "COLOR" && !r.col.source) r.col = x;
        else if (vi.semantic == "TEXCOORD") texInputs.push_back(x);
      }
    } else if (isAttribute(sem)) {
      auto s = attributeSource(doc, in, sem);
      if (!s) return s.error();
      if (!*s) continue;
      Input x{sem, *s, offset, attr(in, "set").as_int(-1)};
      if (sem == "TEXCOORD") texInputs.push_back(x);
      else if (sem == "COLOR" && !r.col.source) r.col = x;  // the first set
      else if (sem == "NORMAL" && !r.nrm.source) r.nrm = x;
    }
  }
  if (!r.pos.source) return doc.error(prim, Errc::invalid_data, "the primitive has no VERTEX input");
  for (const Input& t : texInputs)
    if (wantSet >= 0 && t.set == wantSet) r.tex = t;
  if (!r.tex.source && !texInputs.empty()) r.tex = texInputs.front();
  return r;
}

/// Reads the index lists of one primitive into one part of the builder.
class PrimitiveReader {
public:
  PrimitiveReader(Doc& doc, MeshBuilder& builder, std::uint32_t part, const PrimitiveInputs& in, const std::string& geometry,
                  Scratch& scratch)
      : doc_(doc), b_(builder), part_(part), in_(in), geometry_(geometry), s_(scratch) {}

  Status triangles(pugi::xml_node prim, std::int64_t count);
  Status polylist(pugi::xml_node prim, std::int64_t count);
  Status polygons(pugi::xml_node prim);
  Status strips(pugi::xml_node prim, bool fans);

private:
  /// Checks and adds one corner (the index group at c); its vertex into `out`.
  Status corner(pugi::xml_node pnode, const std::int64_t* c, std::uint32_t& out) {
    Corner k;
    if (index(c, in_.pos, k.position) && (!in_.nrm.source || index(c, in_.nrm, k.normal)) &&
        (!in_.tex.source || index(c, in_.tex, k.uv)) && (!in_.col.source || index(c, in_.col, k.color))) {
      out = b_.addCorner(part_, k);
      if (out != kNoIndex) return {};
    }
    return rangeError(pnode, c);
  }
  static bool index(const std::int64_t* c, const Input& in, std::uint32_t& out) {
    const auto v = static_cast<std::uint64_t>(c[in.offset]);  // negative: huge
    out = static_cast<std::uint32_t>(v);
    return v < in.source->count;
  }
  /// "index V of the SEMANTIC input is out of range (the source has N elements)".
  Error rangeError(pugi::xml_node pnode, const std::int64_t* c) const {
    for (const Input* in : {&in_.pos, &in_.nrm, &in_.tex, &in_.col}) {
      if (!in->source) continue;
      const std::int64_t v = c[in->offset];
      if (v >= 0 && static_cast<std::uint64_t>(v) < in->source->count) continue;
      return doc_.error(pnode, Errc::invalid_data,
                        "index " + std::to_string(v) + " of the " + std::string(in->semantic) +
                            " input is out of range (the source has " + std::to_string(in->source->count) + " elements)");
    }
    return doc_.error(pnode, Errc::invalid_data, "an index is out of range");
  }
  /// True (and the face counted as dropped) when one of the `n` index groups at c
  /// uses a NaN or infinite position.
  bool dropsBad(const std::int64_t* c, std::size_t n) {
    if (s_.bad_position.empty()) return false;
    for (std::size_t i = 0; i < n; ++i) {
      const auto v = static_cast<std::uint64_t>(c[i * in_.stride + in_.pos.offset]);  // negative: huge
      if (v < s_.bad_position.size() && s_.bad_position[v]) {
        ++s_.dropped;
        return true;
      }
    }
    return false;
  }
  /// A polygon given as `n` consecutive index groups starting at c.
  Status polygon(pugi::xml_node pnode, const std::int64_t* c, std::size_t n) {
    if (n < 3 || dropsBad(c, n)) return {};
    if (n == 3) {
      std::uint32_t t[3];
      for (std::size_t i = 0; i < 3; ++i) OSSA_TRY(corner(pnode, c + i * in_.stride, t[i]));
      b_.addTriangle(part_, t[0], t[1], t[2]);
      return {};
    }
    s_.corners.resize(n);
    std::uint32_t* v = s_.corners.data();
    for (std::size_t i = 0; i < n; ++i) OSSA_TRY(corner(pnode, c + i * in_.stride, v[i]));
    if (n > kMaxEarClipCorners)
      doc_.warn("geometry '" + geometry_ + "': polygons of more than " + std::to_string(kMaxEarClipCorners) +
                " vertices are triangulated as fans");
    b_.addPolygon(part_, std::span<const std::uint32_t>(v, n));
    return {};
  }
  /// "<p> holds N indices, not a multiple of the K inputs per vertex".
  Error notMultiple(pugi::xml_node pnode, std::size_t total) const {
    return doc_.error(pnode, Errc::invalid_data,
                      "<p> holds " + std::to_string(total) + " indices, not a multiple of the " + std::to_string(in_.stride) +
                          " inputs per vertex");
  }
  /// A primitive without inputs: the same message, with the <p>'s size.
  Error noInputs(pugi::xml_node pnode, IntReader& reader) const {
    auto total = reader.total();
    if (!total) return total.error();
    return notMultiple(pnode, *total);
  }
  /// A whole <p> (or <h>) into idx: one polygon, strip or hole.
  Status readP(pugi::xml_node pnode) {
    OSSA_TRY(parseInts(doc_, pnode, -1, s_.idx));
    if (in_.stride == 0 || s_.idx.size() % in_.stride != 0) return notMultiple(pnode, s_.idx.size());
    return {};
  }
  /// The corners of the index groups in idx, appended to s_.corners.
  Status addCorners(pugi::xml_node pnode) {
    const std::size_t n = s_.idx.size() / in_.stride, at = s_.corners.size();
    s_.corners.resize(at + n);
    for (std::size_t i = 0; i < n; ++i) OSSA_TRY(corner(pnode, s_.idx.data() + i * in_.stride, s_.corners[at + i]));
    return {};
  }
  Status vcountMismatch(pugi::xml_node pnode, IntReader& reader, std::uint64_t sum) const;
  Status polygonWithHoles(pugi::xml_node ph, std::size_t& holes, std::size_t& uncut);

  Doc& doc_;
  MeshBuilder& b_;
  std::uint32_t part_;
  const PrimitiveInputs& in_;
  const std::string& geometry_;
  Scratch& s_;
};

Status PrimitiveReader::triangles(pugi::xml_node prim, std::int64_t count) {
  pugi::xml_node pnode = prim.child("p");
  if (!pnode) {
    if (count > 0) return doc_.error(prim, Errc::invalid_data, "<triangles count=" + std::to_string(count) + "> has no <p>");
    return {};
  }
  // The indices stream from the text straight into the vertex table, one
  // triangle at a time; the totals are checked at the end.
  IntReader reader(doc_, pnode);
  if (in_.stride == 0) return noInputs(pnode, reader);
  const std::size_t group = 3 * in_.stride;
  const std::size_t maxTriangles = reader.maxRemaining() / group;
  const std::size_t expect = count >= 0 ? std::min(static_cast<std::size_t>(count), maxTriangles) : maxTriangles;
  b_.reserve(part_, 3 * expect, expect);
  s_.idx.resize(group);
  std::size_t got = group;
  while (got == group) {
    OSSA_TRY(reader.read(s_.idx.data(), group, got));
    if (got == group) OSSA_TRY(polygon(pnode, s_.idx.data(), 3));
  }
  const std::size_t total = reader.consumed();
  if (total % in_.stride != 0) return notMultiple(pnode, total);
  if (count >= 0 && total != static_cast<std::size_t>(count) * group)
    return doc_.error(pnode, Errc::invalid_data,
                      "<p> holds " + std::to_string(total) + " indices but count=" + std::to_string(count) + " triangles with " +
                          std::to_string(in_.stride) + " inputs need " + std::to_string(static_cast<std::size_t>(count) * group));
  return {};
}

/// "<vcount> sums to S vertices (S*K indices) but <p> holds N indices".
Status PrimitiveReader::vcountMismatch(pugi::xml_node pnode, IntReader& reader, std::uint64_t sum) const {
  auto total = reader.total();
  if (!total) return total.error();
  if (*total % in_.stride != 0) return notMultiple(pnode, *total);
  return doc_.error(pnode, Errc::invalid_data,
                    "<vcount> sums to " + std::to_string(sum) + " vertices (" + std::to_string(sum * in_.stride) +
                        " indices) but <p> holds " + std::to_string(*total) + " indices");
}

Status PrimitiveReader::polylist(pugi::xml_node prim, std::int64_t count) {
  pugi::xml_node vc = prim.child("vcount");
  pugi::xml_node pnode = prim.child("p");
  if (count > 0 && !vc) return doc_.error(prim, Errc::invalid_data, "<polylist> has no <vcount>");
  if (!pnode) {
    if (count > 0) return doc_.error(prim, Errc::invalid_data, "<polylist> has no <p>");
    return {};
  }
  OSSA_TRY(parseInts(doc_, vc, count, s_.vcount));
  IntReader reader(doc_, pnode);
  if (in_.stride == 0) return noInputs(pnode, reader);
  const std::size_t maxCorners = reader.maxRemaining() / in_.stride;
  std::uint64_t sum = 0, triangles = 0;
  for (std::int64_t v : s_.vcount) {
    if (v < 0) return doc_.error(vc, Errc::invalid_data, "negative vertex count " + std::to_string(v) + " in <vcount>");
    sum += static_cast<std::uint64_t>(v);
    triangles += v >= 3 ? static_cast<std::uint64_t>(v - 2) : 0;
    if (sum > maxCorners) break;
  }
  if (sum > maxCorners) return vcountMismatch(pnode, reader, sum);
  b_.reserve(part_, sum, triangles);
  for (std::int64_t v : s_.vcount) {
    const std::size_t want = static_cast<std::size_t>(v) * in_.stride;
    if (s_.idx.size() < want) s_.idx.resize(want);
    std::size_t got = 0;
    OSSA_TRY(reader.read(s_.idx.data(), want, got));
    if (got != want) return vcountMismatch(pnode, reader, sum);
    OSSA_TRY(polygon(pnode, s_.idx.data(), static_cast<std::size_t>(v)));
  }
  std::size_t extra = 0;
  std::int64_t probe = 0;
  OSSA_TRY(reader.read(&probe, 1, extra));
  if (extra != 0) return vcountMismatch(pnode, reader, sum);
  return {};
}

/// One <ph>: the outer <p> and its <h> holes, cut by the shared triangulator.
Status PrimitiveReader::polygonWithHoles(pugi::xml_node ph, std::size_t& holes, std::size_t& uncut) {
  pugi::xml_node pnode = ph.child("p");
  if (!pnode) return doc_.error(ph, Errc::invalid_data, "<ph> has no <p>");
  s_.corners.clear();
  s_.rings.clear();
  OSSA_TRY(readP(pnode));
  if (dropsBad(s_.idx.data(), s_.idx.size() / in_.stride)) return {};
  OSSA_TRY(addCorners(pnode));
  s_.rings.push_back(static_cast<std::uint32_t>(s_.corners.size()));
  for (pugi::xml_node h : childrenNamed(ph, "h")) {
    OSSA_TRY(readP(h));
    if (dropsBad(s_.idx.data(), s_.idx.size() / in_.stride)) continue;
    const std::size_t before = s_.corners.size();
    OSSA_TRY(addCorners(h));
    s_.rings.push_back(static_cast<std::uint32_t>(s_.corners.size() - before));
    ++holes;
  }
  if (s_.rings.size() == 1) {
    b_.addPolygon(part_, s_.corners);
    return {};
  }
  if (!b_.addPolygonWithHoles(part_, s_.corners, s_.rings)) uncut += s_.rings.size() - 1;
  return {};
}

Status PrimitiveReader::polygons(pugi::xml_node prim) {
  std::size_t holes = 0, uncut = 0;
  for (pugi::xml_node c : prim.children()) {
    if (nameIs(c.name(), "ph")) {
      OSSA_TRY(polygonWithHoles(c, holes, uncut));
    } else if (nameIs(c.name(), "p")) {
      OSSA_TRY(readP(c));
      OSSA_TRY(polygon(c, s_.idx.data(), s_.idx.size() / in_.stride));
    }
  }
  if (uncut > 0)
    doc_.warn("geometry '" + geometry_ + "': " + std::to_string(uncut) + " of " + std::to_string(holes) +
              " polygon holes (<ph>/<h>) could not be cut (a ring of fewer than 3 vertices, more than " +
              std::to_string(kMaxEarClipCorners) + " in all, or no bridge to the outer ring); their outer rings are used");
  return {};
}

Status PrimitiveReader::strips(pugi::xml_node prim, bool fans) {
  for (pugi::xml_node pnode : childrenNamed(prim, "p")) {
    OSSA_TRY(readP(pnode));
    if (s_.idx.size() / in_.stride < 3 || dropsBad(s_.idx.data(), s_.idx.size() / in_.stride)) continue;
    s_.corners.clear();
    OSSA_TRY(addCorners(pnode));
    if (fans) b_.addFan(part_, s_.corners);
    else b_.addStrip(part_, s_.corners);
  }
  return {};
}

/// Per position, 1 when a coordinate is NaN or infinite (nothing when all are finite).
void markNonfinite(const Source& positions, std::vector<std::uint8_t>& bad) {
  if (!positions.nonfinite.at) return;
  bad.assign(positions.count, 0);
  for (std::size_t i = 0; i < positions.count; ++i)
    for (std::size_t k = 0; k < 3; ++k)
      if (!std::isfinite(positions.at(i, k))) bad[i] = 1;
}

/// Warns about faces dropped for NaN or infinite positions, and keeps the first
/// such value for the error when nothing drawable is left (Doc::nonfinite_faces).
void noteDroppedFaces(Doc& doc, const Source& positions, const std::string& geomName, std::size_t dropped) {
  doc.warn("geometry '" + geomName + "': " + std::to_string(dropped) + " faces use NaN or infinite positions (" +
           positions.nonfinite.text + ", line " + std::to_string(doc.lineOfPointer(positions.nonfinite.at)) + ") and are dropped");
  Doc& top = doc.top();
  if (!top.nonfinite_faces)
    top.nonfinite_faces = doc.errorAt(positions.array, positions.nonfinite.at, Errc::invalid_data,
                                      "NaN or infinite number " + positions.nonfinite.text +
                                          " in the positions: the faces that use such values are dropped, and nothing drawable is left");
}

/// The MeshBuilder's view of a geometry's positions, in engine space.
MeshSources sourcesFor(const Doc& doc, const Source* positions) {
  MeshSources s;
  s.positions = viewOf(positions, 3);
  s.position_transform = doc.A;
  s.normal_transform = doc.C;
  s.flip_v = true;  // COLLADA's v points up, Vulkan's down
  return s;
}

/// One primitive element (<triangles>, <polylist>, ...) into the builder.
Status readPrimitive(Doc& doc, pugi::xml_node prim, const VertexInputs& vertices, const MaterialBinding& binding,
                     const std::string& geomName, MeshBuilder& builder, Scratch& scratch) {
  std::string_view kind = prim.name();
  auto count = countAttr(doc, prim, "count", -1, static_cast<std::int64_t>(doc.buffer.size()));
  if (!count) return count.error();
  const char* symbol = attr(prim, "material").value();
  const MaterialBinding::Entry* bound = binding.find(symbol);
  auto in = readInputs(doc, prim, vertices, bound ? bound->texcoord_set : -1);
  if (!in) return in.error();
  const std::uint32_t part = builder.part(symbol);
  builder.useAttributes(viewOf(in->nrm.source, 3), viewOf(in->tex.source, 2), colorView(in->col.source));
  PrimitiveReader reader(doc, builder, part, *in, geomName, scratch);
  if (kind == "triangles") return reader.triangles(prim, *count);
  if (kind == "polylist") return reader.polylist(prim, *count);
  if (kind == "polygons") return reader.polygons(prim);
  return reader.strips(prim, kind == "trifans");
}

}  // namespace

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
  auto verticesNode = meshVertices(doc, mesh);
  if (!verticesNode) return verticesNode.error();
  auto vertices = readVertices(doc, *verticesNode);
  if (!vertices) return vertices.error();

  MeshBuilder builder(sourcesFor(doc, vertices->positions));
  Scratch scratch;
  markNonfinite(*vertices->positions, scratch.bad_position);
  for (pugi::xml_node prim : mesh.children()) {
    std::string_view kind = prim.name();
    if (kind == "triangles" || kind == "polylist" || kind == "polygons" || kind == "tristrips" || kind == "trifans") {
      OSSA_TRY(readPrimitive(doc, prim, *vertices, binding, geomName, builder, scratch));
    } else if (kind == "lines" || kind == "linestrips") {
      doc.warn("geometry '" + geomName + "': <" + std::string(kind) + "> primitives are not drawn; skipped");
    }
  }
  if (scratch.dropped > 0) noteDroppedFaces(doc, *vertices->positions, geomName, scratch.dropped);
  for (BuiltMesh& built : builder.finish(geomName)) result.push_back({std::move(built.mesh), std::move(built.key)});
  return result;
}

}  // namespace ossa::collada
