// Typed JSON reads that fail with the JSON pointer of what is wrong.
#include <cmath>

#include "gltf_internal.hpp"

namespace ossa::gltf {

void fail(const Doc& doc, const Ptr& where, std::string message, Errc code) {
  Error e = makeError(code, std::move(message));
  e.file = doc.file.string();
  e.element = where.str();  // empty for what concerns the whole file (the .glb container, the JSON text)
  throw Fail{std::move(e)};
}

void checkDeadline(const Doc& doc) {
  if (doc.deadline.expired()) throw Fail{importTimeError(doc.file, doc.options->limits.import_seconds)};
}

void checkLimit(const Doc& doc, std::string_view what, std::uint64_t count, std::string_view name, std::uint64_t limit) {
  if (limit == 0 || count <= limit) return;
  Error e = limitError(what, count, name, limit);
  e.file = doc.file.string();
  throw Fail{std::move(e)};
}

const json& topArray(const Doc& doc, const char* key) {
  static const json empty = JsonValue::emptyArray();
  const json* v = doc.root.find(key);
  if (!v) return empty;
  if (!v->is_array()) fail(doc, Ptr{} / key, "is not an array");
  return *v;
}

const json* member(const Doc& doc, const json& obj, const Ptr& at, const char* key) {
  if (!obj.is_object()) fail(doc, at, "is not an object");
  return obj.find(key);
}

std::int64_t indexOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, std::size_t count,
                     std::string_view what, bool required) {
  const json* v = member(doc, obj, at, key);
  if (!v) {
    if (required) fail(doc, at / key, "is missing");
    return -1;
  }
  if (!v->is_number_integer()) fail(doc, at / key, "is not an integer index");
  const std::int64_t i = v->is_number_unsigned() ? static_cast<std::int64_t>(std::min<std::uint64_t>(v->get<std::uint64_t>(), INT64_MAX))
                                                 : v->get<std::int64_t>();
  if (i < 0 || static_cast<std::uint64_t>(i) >= count)
    fail(doc, at / key, std::string(what) + " " + std::to_string(i) + " does not exist (" + std::to_string(count) + " " +
                            std::string(what) + "s)");
  return i;
}

std::uint64_t uintOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, std::uint64_t def) {
  const json* v = member(doc, obj, at, key);
  if (!v) return def;
  if (!v->is_number_integer() || (v->is_number_integer() && !v->is_number_unsigned() && v->get<std::int64_t>() < 0))
    fail(doc, at / key, "is not a non-negative integer");
  return v->get<std::uint64_t>();
}

double numberOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, double def) {
  const json* v = member(doc, obj, at, key);
  if (!v) return def;
  if (!v->is_number() || !std::isfinite(v->get<double>())) fail(doc, at / key, "is not a finite number");
  return v->get<double>();
}

std::string stringOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, std::string def) {
  const json* v = member(doc, obj, at, key);
  if (!v) return def;
  if (!v->is_string()) fail(doc, at / key, "is not a string");
  return v->get<std::string>();
}

bool boolOf(const Doc& doc, const json& obj, const Ptr& at, const char* key, bool def) {
  const json* v = member(doc, obj, at, key);
  if (!v) return def;
  if (!v->is_boolean()) fail(doc, at / key, "is not true or false");
  return v->get<bool>();
}

std::vector<double> numbersOf(const Doc& doc, const json& obj, const Ptr& at, const char* key,
                              std::vector<double> def, std::size_t size) {
  const json* v = member(doc, obj, at, key);
  if (!v) return def;
  if (!v->is_array() || v->size() != size)
    fail(doc, at / key, "is not an array of " + std::to_string(size) + " numbers");
  std::vector<double> out(size);
  for (std::size_t i = 0; i < size; ++i) {
    const json& x = (*v)[i];
    if (!x.is_number() || !std::isfinite(x.get<double>())) fail(doc, at / key / i, "is not a finite number");
    out[i] = x.get<double>();
  }
  return out;
}

}  // namespace ossa::gltf
