#pragma once
// Logging: a thin front over spdlog so that public headers stay free of it.
// Level defaults to `warn`; the app raises it with -v. Messages go to stderr.
#include <string_view>

namespace ossa::log {

enum class Level { trace, debug, info, warn, error, off };

void setLevel(Level level);
Level level();
void write(Level level, std::string_view message);

inline void debug(std::string_view m) { write(Level::debug, m); }
inline void info(std::string_view m) { write(Level::info, m); }
inline void warn(std::string_view m) { write(Level::warn, m); }
inline void error(std::string_view m) { write(Level::error, m); }

}  // namespace ossa::log
