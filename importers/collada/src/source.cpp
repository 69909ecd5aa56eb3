// <source> elements: the data array (with the short-array cache of repeats)
// and the accessor, read once per source and cached by id.
#include "collada_internal.hpp"

#include <algorithm>
#include <cstring>

namespace ossa::collada {

const Doc::ParsedArray* Doc::findArray(std::string_view text, bool is_names, std::int64_t count) const {
  if (text.size() > kArrayCacheBytes) return nullptr;
  for (const ParsedArray& c : array_cache)
    if (c.is_names == is_names && c.text.size() == text.size() && (count < 0 || c.size() == static_cast<std::size_t>(count)) &&
        std::memcmp(c.text.data(), text.data(), text.size()) == 0)
      return &c;
  return nullptr;
}

void Doc::rememberArray(const ParsedArray& array) {
  if (array.text.size() > kArrayCacheBytes || array.size() == 0) return;
  if (array_cache.size() < kArrayCacheEntries) array_cache.push_back(array);
  else array_cache[array_cache_next] = array;
  array_cache_next = (array_cache_next + 1) % kArrayCacheEntries;
}

namespace {

/// The data array of a <source> (float_array, Name_array, ...), or an empty node.
pugi::xml_node dataArray(pugi::xml_node node) {
  for (pugi::xml_node c = node.first_child(); c; c = c.next_sibling()) {
    const char* n = c.name();
    if (nameIs(n, "float_array") || nameIs(n, "Name_array") || nameIs(n, "IDREF_array") || nameIs(n, "int_array") ||
        nameIs(n, "bool_array") || nameIs(n, "SIDREF_array") || nameIs(n, "token_array"))
      return c;
  }
  return {};
}

/// The data array a <source> reads: its own, else the one its accessor's source
/// names elsewhere in the file (an array, or another <source>'s array).
Result<pugi::xml_node> findArray(Doc& doc, pugi::xml_node node) {
  if (pugi::xml_node own = dataArray(node)) return own;
  pugi::xml_node accessor = childNamed(childNamed(node, "technique_common"), "accessor");
  const std::string_view url = attrValue(accessor, "source");
  if (!url.starts_with('#')) return doc.error(node, Errc::invalid_data, "the <source> has no data array");
  pugi::xml_node array = doc.arrayById(url);
  if (!array) {
    pugi::xml_node other = doc.byId(url);
    if (other && nameIs(other.name(), "source") && other != node) array = dataArray(other);
  }
  if (!array)
    return doc.error(accessor, Errc::not_found, "the <source> has no data array and its accessor's source '" + std::string(url) +
                                                    "' names no data array in the file");
  return array;
}

/// The values of a <source>'s data array into src (floats or names).
Status readArray(Doc& doc, pugi::xml_node node, Source& src) {
  auto found = findArray(doc, node);
  if (!found) return found.error();
  const pugi::xml_node array = *found;
  src.array = array;
  auto cnt = countAttr(doc, array, "count", -1, static_cast<std::int64_t>(doc.buffer.size()));
  if (!cnt) return cnt.error();
  const char* an = array.name();
  const bool names = !(nameIs(an, "float_array") || nameIs(an, "int_array"));
  if (nameIs(an, "bool_array")) return doc.error(array, Errc::unsupported, "bool_array sources are not supported here");
  src.is_names = names;
  // An array another <source> read already, whose text went back to the kernel.
  if (auto it = doc.discarded_arrays.find(array.internal_object()); it != doc.discarded_arrays.end()) {
    src.floats = it->second.floats;
    src.nonfinite = it->second.nonfinite;
    src.length = src.floats.size();
    return {};
  }
  // A repeat of a recent short array views its values (its own count is still checked).
  const char* t = textOf(array);
  const std::string_view text(t, std::strlen(t));
  if (const Doc::ParsedArray* c = doc.findArray(text, names, *cnt)) {
    src.floats = c->floats;
    src.names = c->names;
  } else if (names) {
    std::vector<std::string_view>& v = doc.name_store.emplace_back();
    OSSA_TRY(parseNames(doc, array, *cnt, v));
    src.names = v;
    doc.rememberArray({text, true, {}, src.names});
  } else {
    FloatArray& v = doc.float_store.emplace_back();
    OSSA_TRY(parseArrayFloats(doc, array, *cnt, v, src.nonfinite));
    src.floats = v;
    if (!src.nonfinite.at) doc.rememberArray({text, false, src.floats, {}});
    // Read once (getSource keeps the values by id; texts this long are not in the
    // array cache): a large text's pages go back to the kernel, which lowers peak
    // memory by most of the mesh's text (docs/performance.md).
    if (text.size() > Doc::kArrayCacheBytes) {
      doc.buffer.discard(text.data(), text.data() + text.size());
      doc.discarded_arrays.emplace(array.internal_object(), Doc::DiscardedArray{src.floats, src.nonfinite});
    }
  }
  src.length = names ? src.names.size() : src.floats.size();
  return {};
}

/// The <accessor>'s count, stride, offset and params into src, checked against the array's length.
Status readAccessor(Doc& doc, pugi::xml_node accessor, Source& src) {
  const std::int64_t maxCount = static_cast<std::int64_t>(doc.buffer.size());
  pugi::xml_attribute count_a, stride_a, offset_a;
  for (pugi::xml_attribute a = accessor.first_attribute(); a; a = a.next_attribute()) {
    const char* n = a.name();
    if (nameIs(n, "count")) count_a = a;
    else if (nameIs(n, "stride")) stride_a = a;
    else if (nameIs(n, "offset")) offset_a = a;
  }
  auto count = countValue(doc, accessor, count_a, "count", -1, maxCount);
  if (!count) return count.error();
  if (*count < 0) return doc.error(accessor, Errc::invalid_data, "the <accessor> has no count");
  auto stride = countValue(doc, accessor, stride_a, "stride", 1, maxCount);
  if (!stride) return stride.error();
  auto offset = countValue(doc, accessor, offset_a, "offset", 0, maxCount);
  if (!offset) return offset.error();
  if (*stride == 0) return doc.error(accessor, Errc::invalid_data, "accessor stride=0");
  std::size_t params = 0;
  for (pugi::xml_node p : childrenNamed(accessor, "param")) {
    (void)p;
    ++params;
  }
  if (params > static_cast<std::size_t>(*stride))
    return doc.error(accessor, Errc::invalid_data,
                     "accessor has " + std::to_string(params) + " params but stride=" + std::to_string(*stride));
  src.count = static_cast<std::size_t>(*count);
  src.stride = static_cast<std::size_t>(*stride);
  src.offset = static_cast<std::size_t>(*offset);
  src.params = params;
  std::uint64_t need = src.count == 0 ? 0 : src.offset + (src.count - 1) * src.stride + std::max<std::size_t>(params, 1);
  if (need > src.length)
    return doc.error(accessor, Errc::invalid_data,
                     "accessor (count=" + std::to_string(src.count) + ", stride=" + std::to_string(src.stride) +
                         ", offset=" + std::to_string(src.offset) + ") reads past the end of its array of " +
                         std::to_string(src.length) + " values");
  return {};
}

/// The positions of an accessor's named <param>s when an unnamed one (a value not
/// to be read) comes before a named one; empty otherwise (the values are read in order).
std::vector<std::size_t> skippedLayout(pugi::xml_node accessor) {
  std::vector<std::size_t> named;
  bool gap = false;
  std::size_t i = 0;
  for (pugi::xml_node p : childrenNamed(accessor, "param")) {
    if (*attrValue(p, "name")) {
      named.push_back(i);
      gap = gap || named.size() <= i;  // an unnamed one came before
    }
    ++i;
  }
  return gap ? named : std::vector<std::size_t>{};
}

/// A float source whose accessor skips values (unnamed <param>s) as one that holds
/// only the named values, in order: every reader may then take them contiguously.
void compactNamed(Doc& doc, const std::vector<std::size_t>& named, Source& src) {
  FloatArray& v = doc.float_store.emplace_back();
  v.allocate(src.count * named.size());
  v.resize(src.count * named.size());
  for (std::size_t e = 0; e < src.count; ++e)
    for (std::size_t k = 0; k < named.size(); ++k) v.data()[e * named.size() + k] = src.at(e, named[k]);
  src.floats = v;
  src.stride = src.params = named.size();
  src.offset = 0;
  src.length = v.size();
}

/// Reads a <source> element: its data array and accessor (none: every value one element).
Status readSource(Doc& doc, pugi::xml_node node, Source& src) {
  src.node = node;
  OSSA_TRY(readArray(doc, node, src));
  pugi::xml_node accessor = childNamed(childNamed(node, "technique_common"), "accessor");
  if (accessor) {
    OSSA_TRY(readAccessor(doc, accessor, src));
    if (const auto named = skippedLayout(accessor); !named.empty() && !src.is_names) compactNamed(doc, named, src);
    return {};
  }
  src.count = src.length;
  src.stride = 1;
  return {};
}

}  // namespace

Result<const Source*> getSource(Doc& doc, pugi::xml_node referrer, std::string_view url, std::size_t min_stride, bool allow_nonfinite) {
  if (url.empty() || url.front() != '#')
    return doc.error(referrer, Errc::invalid_data, "source reference '" + std::string(url) + "' is not a '#id' reference");
  const std::uint32_t e = doc.idIndex(url);
  if (e == Doc::kNoId) return doc.error(referrer, Errc::not_found, "source '" + std::string(url) + "' names no element in the file");
  pugi::xml_node node = doc.ids[e].second;
  if (!nameIs(node.name(), "source"))
    return doc.error(referrer, Errc::invalid_data, "'" + std::string(url) + "' is a <" + node.name() + ">, not a <source>");
  if (doc.source_of_id.empty()) doc.source_of_id.assign(doc.ids.size(), nullptr);
  const Source*& slot = doc.source_of_id[e];
  if (!slot) {
    Source& src = doc.source_store.emplace_back();
    OSSA_TRY(readSource(doc, node, src));
    slot = &src;
  }
  const Source* s = slot;
  if (s->nonfinite.at && !allow_nonfinite) return nonfiniteError(doc, s->array, s->nonfinite);
  OSSA_TRY(requireWidth(doc, s, min_stride));
  return s;
}

Result<const Source*> positionSource(Doc& doc, pugi::xml_node input) {
  auto s = getSource(doc, input, attrValue(input, "source"), 2, true);
  if (!s) return s;
  const Source* src = *s;
  if (src->stride >= 3) {
    OSSA_TRY(requireWidth(doc, src, 3));
    return src;
  }
  if (auto it = doc.widened.find(src); it != doc.widened.end()) return it->second;
  FloatArray& xyz = doc.float_store.emplace_back();
  xyz.allocate(src->count * 3);
  xyz.resize(src->count * 3);
  for (std::size_t i = 0; i < src->count; ++i) {
    xyz.data()[3 * i] = src->at(i, 0);
    xyz.data()[3 * i + 1] = src->at(i, 1);
    xyz.data()[3 * i + 2] = 0.0f;
  }
  Source& w = doc.source_store.emplace_back(*src);
  w.floats = xyz;
  w.stride = 3;
  w.offset = 0;
  w.length = xyz.size();
  w.params = 3;
  doc.widened.emplace(src, &w);
  doc.warn("source '" + std::string(attrValue(src->node, "id")) + "' holds 2-D positions (X, Y); Z is 0");
  return static_cast<const Source*>(&w);
}

Status requireWidth(const Doc& doc, const Source* s, std::size_t width) {
  if (s->stride < width)
    return doc.error(s->node, Errc::invalid_data,
                     "source stride " + std::to_string(s->stride) + " is too small: " + std::to_string(width) + " values per element are needed");
  if (!s->fits(width))
    return doc.error(s->node, Errc::invalid_data,
                     "accessor (count=" + std::to_string(s->count) + ", stride=" + std::to_string(s->stride) + ", offset=" +
                         std::to_string(s->offset) + ") reads past the end of its array of " + std::to_string(s->length) + " values");
  return {};
}

}  // namespace ossa::collada
