#include "ossa/core/result.hpp"
#include "ossa/core/log.hpp"
#include "ossa/core/math.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include <spdlog/spdlog.h>
#include <spdlog/sinks/stdout_color_sinks.h>

namespace ossa {

std::string Error::str() const {
  std::string s;
  if (!file.empty()) {
    s += file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
  }
  if (!element.empty()) s += element + ": ";
  s += message;
  return s;
}

mat4 toMatrix(const Trs& trs) {
  mat4 m = glm::mat4_cast(trs.rotation);
  m[0] *= trs.scale.x;
  m[1] *= trs.scale.y;
  m[2] *= trs.scale.z;
  m[3] = vec4(trs.translation, 1.0f);
  return m;
}

Trs decompose(const mat4& m) {
  Trs t;
  t.translation = vec3(m[3]);
  vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  float sx = glm::length(c0), sy = glm::length(c1), sz = glm::length(c2);
  if (glm::dot(glm::cross(c0, c1), c2) < 0.0f) sx = -sx;
  t.scale = vec3(sx, sy, sz);
  mat3 r(sx != 0.0f ? c0 / sx : vec3(1, 0, 0), sy != 0.0f ? c1 / sy : vec3(0, 1, 0),
         sz != 0.0f ? c2 / sz : vec3(0, 0, 1));
  // Orthonormalize (Gram-Schmidt) so that quat_cast sees a rotation.
  r[0] = glm::normalize(r[0]);
  r[1] = glm::normalize(r[1] - glm::dot(r[1], r[0]) * r[0]);
  r[2] = glm::cross(r[0], r[1]);
  t.rotation = glm::normalize(glm::quat_cast(r));
  return t;
}

namespace detail {
void assertFailed(const char* condition, const char* message, std::source_location where) {
  std::fprintf(stderr, "ossa: internal contract violated: %s (%s) at %s:%u in %s\n", message, condition,
               where.file_name(), static_cast<unsigned>(where.line()), where.function_name());
  std::fflush(stderr);
  std::abort();
}
}  // namespace detail

namespace log {
namespace {
std::atomic<Level> g_level{Level::warn};
std::shared_ptr<spdlog::logger> logger() {
  static std::shared_ptr<spdlog::logger> l = [] {
    auto lg = spdlog::stderr_color_mt("ossa");
    lg->set_pattern("ossa: %l: %v");
    lg->set_level(spdlog::level::trace);
    return lg;
  }();
  return l;
}
}  // namespace
void setLevel(Level level) { g_level = level; }
Level level() { return g_level; }
void write(Level lv, std::string_view message) {
  if (lv < g_level.load() || lv == Level::off) return;
  logger()->log(static_cast<spdlog::level::level_enum>(static_cast<int>(lv)), "{}", message);
}
}  // namespace log
}  // namespace ossa
