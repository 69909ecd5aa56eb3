// bufferViews and accessors: every offset, stride and count is checked against
// the bufferView and buffer before a byte is read; sparse substitution; the
// spec's normalized-integer mapping (also what KHR_mesh_quantization uses).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "gltf_internal.hpp"
#include "ossa/core/bulk_checks.hpp"

namespace ossa::gltf {
namespace {

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;

int componentSize(int type) {
  switch (type) {
    case kByte: case kUByte: return 1;
    case kShort: case kUShort: return 2;
    case kUInt: case kFloat: return 4;
    default: return 0;
  }
}

/// Components of a type, and rows of a matrix column (0 for non-matrix types).
int componentsOf(std::string_view type, int& rows) {
  rows = 0;
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return rows = 2, 4;
  if (type == "MAT3") return rows = 3, 9;
  if (type == "MAT4") return rows = 4, 16;
  return 0;
}

/// Where the bytes of an accessor (or a sparse part) lie, all checked.
struct View {
  const std::uint8_t* data = nullptr;  ///< first element; null: zeros
  std::size_t stride = 0;              ///< bytes between elements
};

struct Layout {
  int ctype = 0, csize = 0, components = 0, rows = 0;
  std::size_t element_bytes = 0;  ///< bytes one element occupies (matrix columns padded to 4)
  std::size_t count = 0;
  bool normalized = false;
};

std::size_t byteOfComponent(const Layout& l, int c) {
  if (l.rows == 0) return static_cast<std::size_t>(c * l.csize);
  const std::size_t col_stride = (static_cast<std::size_t>(l.rows * l.csize) + 3) & ~std::size_t{3};
  return (c / l.rows) * col_stride + static_cast<std::size_t>((c % l.rows) * l.csize);
}

/// Resolves bufferView `view_index` + `offset` for `count` elements of `l`, checking bounds.
View locate(const Doc& doc, std::size_t view_index, std::uint64_t offset, const Layout& l, std::size_t acc_index,
            const Ptr& at, bool allow_stride) {
  const json& views = topArray(doc, "bufferViews");
  const Ptr vp = Ptr{} / "bufferViews" / view_index;
  const json& v = views[view_index];
  const std::size_t buffer = static_cast<std::size_t>(indexOf(doc, v, vp, "buffer", doc.buffers.size(), "buffer"));
  const std::uint64_t vo = uintOf(doc, v, vp, "byteOffset", 0), vl = uintOf(doc, v, vp, "byteLength", 0);
  if (!member(doc, v, vp, "byteLength")) fail(doc, vp / "byteLength", "is missing");
  if (vo > doc.buffers[buffer].byte_length || vl > doc.buffers[buffer].byte_length - vo)
    fail(doc, vp, "bufferView " + std::to_string(view_index) + " reads past the end of buffer " + std::to_string(buffer));
  std::uint64_t stride = uintOf(doc, v, vp, "byteStride", 0);
  if (stride != 0 && (stride < 4 || stride > 252 || stride % 4 != 0))
    fail(doc, vp / "byteStride", "byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..252");
  if (stride != 0 && !allow_stride) fail(doc, vp / "byteStride", "a sparse or index bufferView cannot have a byteStride");
  if (stride == 0) stride = l.element_bytes;
  if (stride < l.element_bytes)
    fail(doc, vp / "byteStride", "byteStride " + std::to_string(stride) + " is smaller than an element of accessor " +
                                     std::to_string(acc_index) + " (" + std::to_string(l.element_bytes) + " bytes)");
  const bool overflows = l.count > 0 && (l.count - 1) > (UINT64_MAX - offset - l.element_bytes) / stride;
  const std::uint64_t need = overflows ? UINT64_MAX : offset + (l.count == 0 ? 0 : (l.count - 1) * stride + l.element_bytes);
  if (offset > vl || need > vl)
    fail(doc, at, "accessor " + std::to_string(acc_index) + " reads past the end of bufferView " + std::to_string(view_index));
  return {doc.buffers[buffer].data + vo + offset, static_cast<std::size_t>(stride)};
}

double readComponent(const std::uint8_t* p, int ctype, bool normalized) {
  switch (ctype) {
    case kByte: { std::int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case kUByte: return normalized ? *p / 255.0 : *p;
    case kShort: { std::int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case kUShort: { std::uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case kUInt: { std::uint32_t v; std::memcpy(&v, p, 4); return normalized ? v / 4294967295.0 : v; }
    default: { float v; std::memcpy(&v, p, 4); return v; }
  }
}

Layout layoutOf(const Doc& doc, const json& a, const Ptr& ap, std::initializer_list<std::string_view> types) {
  Layout l;
  l.ctype = static_cast<int>(uintOf(doc, a, ap, "componentType", 0));
  l.csize = componentSize(l.ctype);
  if (l.csize == 0) fail(doc, ap / "componentType", "componentType " + std::to_string(l.ctype) + " is not a glTF type");
  const std::string type = stringOf(doc, a, ap, "type");
  l.components = componentsOf(type, l.rows);
  if (l.components == 0) fail(doc, ap / "type", "type '" + type + "' is not a glTF accessor type");
  if (types.size() && std::find(types.begin(), types.end(), type) == types.end())
    fail(doc, ap / "type", "type " + type + " is not what this accessor is used for");
  l.element_bytes = byteOfComponent(l, l.components - 1) + static_cast<std::size_t>(l.csize);
  if (l.rows) l.element_bytes = (l.element_bytes + 3) & ~std::size_t{3};
  if (!member(doc, a, ap, "count")) fail(doc, ap / "count", "is missing");
  l.count = uintOf(doc, a, ap, "count", 0);
  if (l.count == 0) fail(doc, ap / "count", "count is 0");
  l.normalized = boolOf(doc, a, ap, "normalized", false);
  if (l.normalized && (l.ctype == kFloat || l.ctype == kUInt))
    fail(doc, ap / "normalized", "normalized is only allowed for 8- and 16-bit components");
  return l;
}

/// Where an accessor's dense and sparse bytes lie, every bound checked before anything is allocated.
struct Plan {
  View dense;                     ///< data null: zeros
  View sparse_indices, sparse_values;
  Layout sparse_index_layout;
  std::size_t sparse_count = 0;
  Ptr sparse_at;
};

Plan planSparse(const Doc& doc, const json& sparse, const Ptr& sp, const Layout& l, std::size_t index, Plan plan) {
  const std::uint64_t n = uintOf(doc, sparse, sp, "count", 0);
  if (n == 0 || n > l.count) fail(doc, sp / "count", "sparse count " + std::to_string(n) + " is not in 1.." + std::to_string(l.count));
  const json* idx = member(doc, sparse, sp, "indices");
  const json* val = member(doc, sparse, sp, "values");
  if (!idx || !val) fail(doc, sp, "sparse needs indices and values");
  const std::size_t nviews = topArray(doc, "bufferViews").size();
  Layout il{static_cast<int>(uintOf(doc, *idx, sp / "indices", "componentType", 0)), 0, 1, 0, 0, n, false};
  if (il.ctype != kUByte && il.ctype != kUShort && il.ctype != kUInt)
    fail(doc, sp / "indices" / "componentType", "sparse indices must be unsigned integers");
  il.csize = componentSize(il.ctype);
  il.element_bytes = static_cast<std::size_t>(il.csize);
  Layout vl = l;
  vl.count = n;
  plan.sparse_indices = locate(doc, static_cast<std::size_t>(indexOf(doc, *idx, sp / "indices", "bufferView", nviews, "bufferView")),
                               uintOf(doc, *idx, sp / "indices", "byteOffset", 0), il, index, sp / "indices", false);
  plan.sparse_values = locate(doc, static_cast<std::size_t>(indexOf(doc, *val, sp / "values", "bufferView", nviews, "bufferView")),
                              uintOf(doc, *val, sp / "values", "byteOffset", 0), vl, index, sp / "values", false);
  plan.sparse_index_layout = il;
  plan.sparse_count = n;
  plan.sparse_at = sp;
  return plan;
}

Plan planAccessor(const Doc& doc, std::size_t index, const Ptr& at, const Layout& l) {
  const json& a = topArray(doc, "accessors")[index];
  const Ptr ap = Ptr{} / "accessors" / index;
  const std::int64_t view = indexOf(doc, a, ap, "bufferView", topArray(doc, "bufferViews").size(), "bufferView", false);
  constexpr std::size_t kMaxZeroCount = 1u << 26;  // an accessor without data cannot ask for more than this
  if (view < 0 && l.count > kMaxZeroCount) fail(doc, ap / "count", "count " + std::to_string(l.count) + " is too large");
  Plan plan;
  if (view >= 0) plan.dense = locate(doc, static_cast<std::size_t>(view), uintOf(doc, a, ap, "byteOffset", 0), l, index, at, true);
  const json* sparse = member(doc, a, ap, "sparse");
  return sparse ? planSparse(doc, *sparse, ap / "sparse", l, index, plan) : plan;
}

/// Calls out(i, c, value) for every component, dense data first, then the sparse substitutions.
template <class Out>
void walk(const Doc& doc, const Plan& p, const Layout& l, Out&& out, bool dense = true) {
  if (dense && p.dense.data)
    for (std::size_t i = 0; i < l.count; ++i)
      for (int c = 0; c < l.components; ++c)
        out(i, c, readComponent(p.dense.data + i * p.dense.stride + byteOfComponent(l, c), l.ctype, l.normalized));
  for (std::size_t k = 0; k < p.sparse_count; ++k) {
    const auto i = static_cast<std::uint64_t>(readComponent(p.sparse_indices.data + k * p.sparse_indices.stride, p.sparse_index_layout.ctype, false));
    if (i >= l.count) fail(doc, p.sparse_at / "indices", "sparse index " + std::to_string(i) + " is out of range (count " + std::to_string(l.count) + ")");
    for (int c = 0; c < l.components; ++c)
      out(i, c, readComponent(p.sparse_values.data + k * p.sparse_values.stride + byteOfComponent(l, c), l.ctype, l.normalized));
  }
}

const json& accessorAt(const Doc& doc, std::size_t index, const Ptr& at) {
  const json& acc = topArray(doc, "accessors");
  if (index >= acc.size()) fail(doc, at, "accessor " + std::to_string(index) + " does not exist (" + std::to_string(acc.size()) + " accessors)");
  return acc[index];
}

template <class T>
void widen(const View& v, const Layout& l, std::vector<std::uint32_t>& out) {
  const auto nc = static_cast<std::size_t>(l.components);
  if (v.stride == nc * sizeof(T)) {  // tightly packed: one flat run of values
    const std::size_t total = l.count * nc;
    if constexpr (sizeof(T) == sizeof(std::uint32_t)) {
      std::memcpy(out.data(), v.data, total * sizeof(T));
    } else {
      for (std::size_t k = 0; k < total; ++k) {
        T x;
        std::memcpy(&x, v.data + k * sizeof(T), sizeof(T));
        out[k] = x;
      }
    }
    return;
  }
  for (std::size_t i = 0; i < l.count; ++i)
    for (std::size_t c = 0; c < nc; ++c) {
      T x;
      std::memcpy(&x, v.data + i * v.stride + c * sizeof(T), sizeof(T));
      out[i * nc + c] = x;
    }
}

}  // namespace

std::size_t accessorCount(const Doc& doc, std::size_t index, const Ptr& at) {
  const Layout l = layoutOf(doc, accessorAt(doc, index, at), Ptr{} / "accessors" / index, {});
  planAccessor(doc, index, at, l);  // bounds first: a count past its bufferView is that error, not a limit
  return l.count;
}

namespace {

/// True when an accessor is float data with no sparse part: its elements can be copied as they are.
bool plainFloats(const Plan& p, const Layout& l) { return p.dense.data && p.sparse_count == 0 && l.ctype == kFloat && l.rows == 0; }

/// Copies `count` elements of `T` (trivially copyable) from a view: one range when tightly packed, else one memcpy each.
template <class T>
void copyElements(const View& v, std::size_t count, std::vector<T>& out) {
  if (v.stride == sizeof(T) && reinterpret_cast<std::uintptr_t>(v.data) % alignof(T) == 0) {
    const T* first = reinterpret_cast<const T*>(v.data);
    out.assign(first, first + count);
    return;
  }
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    T e;
    std::memcpy(&e, v.data + i * v.stride, sizeof(T));
    out.push_back(e);
  }
}

void checkFinite(const Doc& doc, const float* values, std::size_t n, std::size_t components, std::size_t index, const Ptr& at) {
  const std::size_t k = firstNonFinite(values, n);
  if (k < n) fail(doc, at, "accessor " + std::to_string(index) + " element " + std::to_string(k / components) + " is not a finite number");
}

}  // namespace

FloatData readFloats(const Doc& doc, std::size_t index, const Ptr& at, std::initializer_list<std::string_view> types,
                     bool allow_int) {
  const Layout l = layoutOf(doc, accessorAt(doc, index, at), Ptr{} / "accessors" / index, types);
  if (!allow_int && l.ctype != kFloat) fail(doc, at, "accessor " + std::to_string(index) + " must hold floats");
  const Plan plan = planAccessor(doc, index, at, l);
  FloatData d;
  d.count = l.count;
  d.components = l.components;
  const auto nc = static_cast<std::size_t>(l.components);
  if (plainFloats(plan, l) && plan.dense.stride == nc * 4) {  // the common case: the floats as they are
    copyElements(View{plan.dense.data, 4}, l.count * nc, d.values);  // tightly packed: one float after another
  } else {
    d.values.assign(l.count * nc, 0.0f);
    walk(doc, plan, l, [&](std::size_t i, int c, double v) { d.values[i * nc + static_cast<std::size_t>(c)] = static_cast<float>(v); });
  }
  checkFinite(doc, d.values.data(), d.values.size(), nc, index, at);
  return d;
}

template <class V>
std::vector<V> readVectors(const Doc& doc, std::size_t index, const Ptr& at, std::string_view type) {
  const Layout l = layoutOf(doc, accessorAt(doc, index, at), Ptr{} / "accessors" / index, {type});
  const Plan plan = planAccessor(doc, index, at, l);
  std::vector<V> out;
  constexpr auto n = static_cast<std::size_t>(V::length());
  static_assert(sizeof(V) == n * sizeof(float));
  if (plainFloats(plan, l)) {
    copyElements(plan.dense, l.count, out);
  } else {
    out.resize(l.count);
    walk(doc, plan, l, [&](std::size_t i, int c, double v) { out[i][c] = static_cast<float>(v); });
  }
  checkFinite(doc, &out[0][0], out.size() * n, n, index, at);
  return out;
}
template std::vector<vec2> readVectors<vec2>(const Doc&, std::size_t, const Ptr&, std::string_view);
template std::vector<vec3> readVectors<vec3>(const Doc&, std::size_t, const Ptr&, std::string_view);

UintData readUints(const Doc& doc, std::size_t index, const Ptr& at, std::initializer_list<std::string_view> types) {
  const Layout l = layoutOf(doc, accessorAt(doc, index, at), Ptr{} / "accessors" / index, types);
  if (l.ctype != kUByte && l.ctype != kUShort && l.ctype != kUInt)
    fail(doc, at, "accessor " + std::to_string(index) + " must hold unsigned integers");
  if (l.normalized) fail(doc, at, "accessor " + std::to_string(index) + " must not be normalized");
  const Plan plan = planAccessor(doc, index, at, l);
  UintData d;
  d.count = l.count;
  d.components = l.components;
  d.values.assign(l.count * static_cast<std::size_t>(l.components), 0u);
  if (plan.dense.data && plan.sparse_count == 0) {  // the common case: widened without a per-component switch
    switch (l.ctype) {
      case kUByte: widen<std::uint8_t>(plan.dense, l, d.values); break;
      case kUShort: widen<std::uint16_t>(plan.dense, l, d.values); break;
      default: widen<std::uint32_t>(plan.dense, l, d.values); break;
    }
    return d;
  }
  walk(doc, plan, l, [&](std::size_t i, int c, double v) { d.values[i * static_cast<std::size_t>(l.components) + static_cast<std::size_t>(c)] = static_cast<std::uint32_t>(v); });
  return d;
}

}  // namespace ossa::gltf
