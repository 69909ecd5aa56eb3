#include "ossa/assets/importer.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace ossa {
namespace {

/// Closes a dlopen() handle.
struct ModuleHandle {
  void* handle = nullptr;
  explicit ModuleHandle(void* h) : handle(h) {}
  ModuleHandle(const ModuleHandle&) = delete;
  ModuleHandle& operator=(const ModuleHandle&) = delete;
  ~ModuleHandle() {
    if (handle != nullptr) dlclose(handle);
  }
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Error fileError(Errc code, std::string message, const std::filesystem::path& path) {
  Error e = makeError(code, std::move(message));
  e.file = path.string();
  return e;
}

/// Checks that `path` is a readable, non-empty regular file and returns its first `max` bytes.
Result<std::string> readHead(const std::filesystem::path& path, std::size_t max) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return fileError(Errc::io, "no such file", path);
  if (std::filesystem::is_directory(st)) return fileError(Errc::io, "is a directory", path);
  if (!std::filesystem::is_regular_file(st)) return fileError(Errc::io, "not a regular file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return fileError(Errc::io, std::string("cannot be opened for reading: ") + std::strerror(errno), path);
  std::string head(max, '\0');
  in.read(head.data(), static_cast<std::streamsize>(max));
  if (in.bad()) return fileError(Errc::io, "read failed", path);
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.empty()) return fileError(Errc::parse, "empty file", path);
  return head;
}

/// Refuses a file over `max` bytes (0: no limit) before anything reads it.
Status checkFileSize(const std::filesystem::path& path, std::uint64_t max) {
  if (max == 0) return {};
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size <= max) return {};  // a missing or special file is find()'s error
  return fileError(Errc::limit,
                   "the file has " + std::to_string(size) + " bytes, over the limit max_file_bytes = " + std::to_string(max),
                   path);
}

}  // namespace

Error importTimeError(const std::filesystem::path& path, double seconds) {
  char value[32];
  std::snprintf(value, sizeof value, "%g", seconds);
  return fileError(Errc::limit, std::string("the import took longer than the limit import_seconds = ") + value + " s", path);
}

struct ImporterRegistry::Impl {
  // Declared first so that it is destroyed last: importers from a module must
  // be destroyed before the module is unloaded.
  std::vector<std::unique_ptr<ModuleHandle>> modules;
  std::vector<std::unique_ptr<Importer>> importers;

  ~Impl() { importers.clear(); }
};

ImporterRegistry::ImporterRegistry() : impl_(std::make_unique<Impl>()) {}
ImporterRegistry::~ImporterRegistry() = default;
ImporterRegistry::ImporterRegistry(ImporterRegistry&&) noexcept = default;
ImporterRegistry& ImporterRegistry::operator=(ImporterRegistry&&) noexcept = default;

void ImporterRegistry::add(std::unique_ptr<Importer> importer) {
  OSSA_ASSERT(impl_ != nullptr, "ImporterRegistry used after move");
  OSSA_ASSERT(importer != nullptr, "ImporterRegistry::add(nullptr)");
  impl_->importers.push_back(std::move(importer));
}

Status ImporterRegistry::loadModule(const std::filesystem::path& path) {
  OSSA_ASSERT(impl_ != nullptr, "ImporterRegistry used after move");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fileError(Errc::io, "plugin module not found or not a regular file", path);
  void* raw = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (raw == nullptr) {
    const char* why = dlerror();
    return fileError(Errc::io, std::string("cannot load plugin module: ") + (why != nullptr ? why : "unknown error"), path);
  }
  auto module = std::make_unique<ModuleHandle>(raw);
  dlerror();
  void* sym = dlsym(raw, kCreateImporterSymbol);
  if (sym == nullptr) {
    return fileError(Errc::not_found, std::string("plugin module does not export ") + kCreateImporterSymbol, path);
  }
  auto create = reinterpret_cast<CreateImporterFn>(sym);
  std::unique_ptr<Importer> importer(create(kImporterAbi));
  if (importer == nullptr) {
    return fileError(Errc::unsupported,
                     std::string(kCreateImporterSymbol) + " returned no importer (plugin built for another ABI than " +
                         std::to_string(kImporterAbi) + "?)",
                     path);
  }
  impl_->modules.push_back(std::move(module));
  impl_->importers.push_back(std::move(importer));
  return {};
}

std::vector<const Importer*> ImporterRegistry::importers() const {
  OSSA_ASSERT(impl_ != nullptr, "ImporterRegistry used after move");
  std::vector<const Importer*> out;
  out.reserve(impl_->importers.size());
  for (const auto& i : impl_->importers) out.push_back(i.get());
  return out;
}

Result<const Importer*> ImporterRegistry::find(const std::filesystem::path& path) const {
  OSSA_ASSERT(impl_ != nullptr, "ImporterRegistry used after move");
  auto head = readHead(path, 4096);
  if (!head) return head.error();
  for (const auto& i : impl_->importers)
    if (i->sniff(*head)) return static_cast<const Importer*>(i.get());
  const std::string ext = lower(path.extension().string());
  if (!ext.empty()) {
    for (const auto& i : impl_->importers)
      for (const auto& e : i->extensions())
        if (lower(e) == ext) return static_cast<const Importer*>(i.get());
  }
  return fileError(Errc::unsupported,
                   "no importer for " + path.filename().string() + " (" + std::to_string(impl_->importers.size()) +
                       " registered; none recognised its content or the extension '" + ext + "')",
                   path);
}

Result<ModelAsset> ImporterRegistry::import(const std::filesystem::path& path, const ImportOptions& options) const {
  const Deadline deadline = Deadline::after(options.limits.import_seconds);
  OSSA_TRY(checkFileSize(path, options.limits.max_file_bytes));
  auto importer = find(path);
  if (!importer) return importer.error();
  auto asset = (*importer)->import(path, options);
  if (!asset) {
    if (asset.error().file.empty()) asset.error().file = path.string();
    return asset.error();
  }
  if (Status st = checkImportLimits(*asset, options.limits); !st) {
    st.error().file = path.string();
    return st.error();
  }
  if (deadline.expired()) return importTimeError(path, options.limits.import_seconds);
  if (asset->format.empty()) asset->format = std::string((*importer)->name());
  if (asset->path.empty()) asset->path = path;
  // Whichever plugin made it (a module built elsewhere, a new format), nothing
  // inconsistent reaches the engine.
  if (Status v = asset->validate(); !v) {
    Error e = v.error();
    e.file = path.string();
    e.message = "the " + std::string((*importer)->name()) + " importer returned inconsistent data: " + e.message;
    return e;
  }
  return asset;
}

}  // namespace ossa
