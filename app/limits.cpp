#include "limits.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace ossa::app {
namespace {

using nlohmann::json;

Error limitsError(const std::string& file, const std::string& pointer, const std::string& what) {
  return makeError(Errc::invalid_argument, file + ": " + pointer + ": " + what);
}

/// "/key" with '~' and '/' escaped (RFC 6901).
std::string pointer(const std::string& key) {
  std::string p = "/";
  for (char c : key) p += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return p;
}

/// A whole number in [0, max].
Result<std::uint64_t> count(const json& v, const std::string& file, const std::string& key, std::uint64_t max) {
  if (v.is_number_unsigned() && v.get<std::uint64_t>() <= max) return v.get<std::uint64_t>();
  return limitsError(file, pointer(key), "must be a whole number from 0 to " + std::to_string(max) + ", got " + v.dump());
}

/// Seconds: a finite number >= 0.
Result<double> seconds(const json& v, const std::string& file, const std::string& key) {
  if (v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() >= 0.0 && v.get<double>() <= 1e9)
    return v.get<double>();
  return limitsError(file, pointer(key), "must be a number of seconds from 0 to 1e9, got " + v.dump());
}

constexpr std::uint64_t kAny = std::uint64_t{1} << 62;
constexpr const char* kKeys =
    "max_file_bytes, max_vertices, max_triangles, max_joints, max_clips, max_keys, import_seconds, render_seconds, "
    "max_texture_size, max_texture_memory_mib";

Status applyKey(const std::string& key, const json& v, const std::string& file, TextureArgs& a, const LimitFlagsGiven& given) {
  std::uint64_t* counts[] = {&a.limits.max_file_bytes, &a.limits.max_vertices, &a.limits.max_triangles,
                             &a.limits.max_joints,     &a.limits.max_clips,    &a.limits.max_keys};
  const char* names[] = {"max_file_bytes", "max_vertices", "max_triangles", "max_joints", "max_clips", "max_keys"};
  for (int i = 0; i < 6; ++i) {
    if (key != names[i]) continue;
    auto n = count(v, file, key, kAny);
    if (!n) return n.error();
    *counts[i] = *n;
    return {};
  }
  if (key == "import_seconds" || key == "render_seconds") {
    auto s = seconds(v, file, key);
    if (!s) return s.error();
    if (key == "import_seconds") a.limits.import_seconds = *s;
    else if (!given.timeout) a.render_seconds = *s;
    return {};
  }
  if (key == "max_texture_size") {
    auto n = count(v, file, key, 16384);
    if (!n) return n.error();
    if (!given.max_texture_size) a.max_size = static_cast<int>(*n);
    return {};
  }
  if (key == "max_texture_memory_mib") {
    auto n = count(v, file, key, std::uint64_t{1} << 24);
    if (!n) return n.error();
    if (!given.max_texture_memory) a.max_memory_mib = *n;
    return {};
  }
  return limitsError(file, pointer(key), std::string("unknown limit (the limits are ") + kKeys + ")");
}

}  // namespace

Status applyLimitsJson(const std::string& text, const std::string& file, TextureArgs& args, const LimitFlagsGiven& given) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    return makeError(Errc::parse, file + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) return limitsError(file, "(the document)", "must be a JSON object of limits, got " + std::string(doc.type_name()));
  TextureArgs out = args;
  for (const auto& [key, value] : doc.items()) OSSA_TRY(applyKey(key, value, file, out, given));
  args = out;
  return {};
}

Status applyLimitsFile(TextureArgs& args, const LimitFlagsGiven& given) {
  if (args.limits_file.empty()) return {};
  std::ifstream in(args.limits_file, std::ios::binary);
  if (!in) return makeError(Errc::io, args.limits_file + ": cannot be read (--limits)");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > (1u << 20)) return makeError(Errc::invalid_argument, args.limits_file + ": a limits file over 1 MiB");
  return applyLimitsJson(ss.str(), args.limits_file, args, given);
}

}  // namespace ossa::app
