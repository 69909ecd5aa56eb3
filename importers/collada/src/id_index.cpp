// The id index of a document: every element with an id, in document order,
// and an open-addressing hash table into it (Doc::ids, Doc::id_slots).
#include "collada_internal.hpp"

#include <cstring>

namespace ossa::collada {
namespace {

/// A fast hash of an id (8 bytes at a time, inline): ids are long ("#boyShape-skin-map-channel1").
inline std::uint64_t hashId(std::string_view s) {
  constexpr std::uint64_t kMul = 0x9E3779B97F4A7C15ull;
  std::uint64_t h = s.size() * kMul;
  const char* p = s.data();
  std::size_t n = s.size();
  for (; n >= 8; n -= 8, p += 8) {
    std::uint64_t w;
    std::memcpy(&w, p, sizeof w);
    h = (h ^ w) * kMul;
    h ^= h >> 29;
  }
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < n; ++i) w |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  h = (h ^ w) * kMul;
  return h ^ (h >> 32);
}

/// "float_array", "Name_array", ...: an element name ending in "_array".
bool isArrayName(const char* name) {
  const std::size_t n = std::strlen(name);
  return n > 6 && std::memcmp(name + n - 6, "_array", 6) == 0;
}

}  // namespace

void Doc::indexIds() {
  std::size_t size = 16;
  while (size < 2 * ids.size()) size *= 2;
  id_slots.assign(size, kNoId);
  const std::size_t mask = size - 1;
  for (std::size_t e = 0; e < ids.size(); ++e) {
    for (std::size_t i = hashId(ids[e].first) & mask;; i = (i + 1) & mask) {
      if (id_slots[i] == kNoId) {
        id_slots[i] = static_cast<std::uint32_t>(e);
        break;
      }
      if (ids[id_slots[i]].first == ids[e].first) break;  // a duplicate id: the first one stays
    }
  }
}

std::uint32_t Doc::idIndex(std::string_view ref) const {
  if (!ref.empty() && ref.front() == '#') ref.remove_prefix(1);
  if (id_slots.empty()) return kNoId;
  const std::size_t mask = id_slots.size() - 1;
  for (std::size_t i = hashId(ref) & mask;; i = (i + 1) & mask) {
    const std::uint32_t e = id_slots[i];
    if (e == kNoId || ids[e].first == ref) return e;
  }
}

pugi::xml_node Doc::byId(std::string_view ref) const {
  const std::uint32_t e = idIndex(ref);
  return e == kNoId ? pugi::xml_node() : ids[e].second;
}

Result<pugi::xml_node> Doc::ref(pugi::xml_node node, const char* attr) {
  pugi::xml_attribute a = collada::attr(node, attr);
  if (!a || !*a.value()) return error(node, Errc::invalid_data, std::string("missing attribute '") + attr + "'");
  return resolveUrl(*this, node, a.value());
}

namespace {
/// Calls f(element, its id) for every element under `root` with an id, in document
/// order. An iterative walk: deep documents must not overflow the stack (every
/// pugixml accessor is a call, so each node costs as few as possible).
template <typename F>
void forEachId(pugi::xml_node root, F f) {
  pugi::xml_node n = root;
  while (true) {
    if (n.type() == pugi::node_element) {
      if (const char* id = attr(n, "id").value(); *id) f(n, id);
      if (pugi::xml_node c = n.first_child()) {
        n = c;
        continue;
      }
    }
    // Up to the nearest ancestor with a next sibling, never past the root.
    pugi::xml_node next;
    while (n != root && !(next = n.next_sibling())) n = n.parent();
    if (!next) break;
    n = next;
  }
}
}  // namespace

void indexDocumentIds(Doc& doc) {
  // Data arrays (float_array, Name_array, ...) are looked up by id only when a
  // <source> has none of its own (Doc::arrayById): they stay out of the index.
  forEachId(doc.root, [&](pugi::xml_node n, const char* id) {
    if (!isArrayName(n.name())) doc.ids.emplace_back(std::string_view(id), n);
  });
  doc.indexIds();
}

pugi::xml_node Doc::arrayById(std::string_view ref) {
  if (!array_ids_indexed) {
    array_ids_indexed = true;
    forEachId(root, [&](pugi::xml_node n, const char* id) {
      if (isArrayName(n.name())) array_ids.emplace(std::string_view(id), n);
    });
  }
  if (!ref.empty() && ref.front() == '#') ref.remove_prefix(1);
  auto it = array_ids.find(ref);
  return it == array_ids.end() ? pugi::xml_node() : it->second;
}

}  // namespace ossa::collada
