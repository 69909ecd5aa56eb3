#pragma once
// What every importer does with a file reference in a model: decode its
// percent escapes and check that the file it names stays in the model's
// folder. One policy for all formats (docs/reliability.md, "Paths").
#include <filesystem>
#include <string>
#include <string_view>

namespace ossa {

/// `s` with every valid %XX escape replaced by its byte; invalid escapes are kept as written.
std::string percentDecode(std::string_view s);

/// True when `path`'s real location (symbolic links resolved) is inside `dir`'s
/// real location. A hard link is a name inside the folder, so it is inside.
bool realPathInside(const std::filesystem::path& dir, const std::filesystem::path& path);

}  // namespace ossa
