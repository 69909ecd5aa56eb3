#pragma once
// Builds small glTF documents in a test: typed arrays go into one buffer (a
// base64 data URI, or a .bin / .glb beside the file), accessors are added per
// array, and the test fills in the rest of the JSON.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ossa/gltf/gltf_importer.hpp"

namespace ossa::test {

using json = nlohmann::json;

inline std::string base64(const std::vector<std::uint8_t>& b) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < b.size(); i += 3) {
    const std::uint32_t v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == b.size()) out += {t[b[i] >> 2], t[(b[i] & 3) << 4], '=', '='};
  if (i + 2 == b.size()) out += {t[b[i] >> 2], t[((b[i] & 3) << 4) | (b[i + 1] >> 4)], t[(b[i + 1] & 15) << 2], '='};
  return out;
}

inline std::filesystem::path gltfScratch() {
  static std::atomic<int> counter{0};
  const char* out = std::getenv("OSSA_TEST_OUT");
  std::filesystem::path base = out && *out ? std::filesystem::path(out) : std::filesystem::temp_directory_path();
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string stem = info ? std::string(info->test_suite_name()) + "_" + info->name() : "fixture";
  std::filesystem::path dir = base / "gltf_fixtures" / (stem + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  return dir;
}

struct GltfBuilder {
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<std::uint8_t> bin;

  /// Appends raw bytes (4-aligned) as a bufferView; returns its index.
  int view(const void* data, std::size_t bytes, int stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t off = bin.size();
    bin.resize(off + bytes);
    std::memcpy(bin.data() + off, data, bytes);
    json v = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  /// An accessor over `values` (componentType `ctype`, `type`).
  template <class T>
  int accessor(const std::vector<T>& values, int ctype, const std::string& type, std::size_t count, bool normalized = false) {
    json a = {{"bufferView", view(values.data(), values.size() * sizeof(T))}, {"componentType", ctype}, {"type", type}, {"count", count}};
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int floats(const std::vector<float>& v, const std::string& type) {
    const std::size_t n = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
    return accessor(v, 5126, type, v.size() / n);
  }
  /// A one-node scene with `primitive` on mesh 0.
  void singleMesh(const json& primitive) {
    doc["meshes"] = json::array({{{"primitives", json::array({primitive})}}});
    doc["nodes"] = json::array({{{"mesh", 0}}});
    doc["scenes"] = json::array({{{"nodes", {0}}}});
  }
  /// The positions of a unit quad (4 vertices) as accessor.
  int quad() { return floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3"); }

  /// Writes .gltf with the buffer as a data URI; returns the path.
  std::filesystem::path writeEmbedded(const std::string& name = "model.gltf") {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    const auto p = gltfScratch() / name;
    std::ofstream(p, std::ios::binary) << d.dump();
    return p;
  }
  /// Writes .gltf + model.bin.
  std::filesystem::path writeExternal(const std::string& name = "model.gltf") {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}, {"uri", "model.bin"}}});
    const auto dir = gltfScratch();
    std::ofstream(dir / name, std::ios::binary) << d.dump();
    std::ofstream(dir / "model.bin", std::ios::binary).write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
    return dir / name;
  }
  /// The .glb container bytes.
  std::string glbBytes() const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string j = d.dump();
    while (j.size() % 4) j += ' ';
    std::vector<std::uint8_t> b = bin;
    while (b.size() % 4) b.push_back(0);
    auto u32 = [](std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
    std::string out = "glTF";
    u32(out, 2);
    u32(out, static_cast<std::uint32_t>(12 + 8 + j.size() + 8 + b.size()));
    u32(out, static_cast<std::uint32_t>(j.size()));
    u32(out, 0x4E4F534A);
    out += j;
    u32(out, static_cast<std::uint32_t>(b.size()));
    u32(out, 0x004E4942);
    out.append(reinterpret_cast<const char*>(b.data()), b.size());
    return out;
  }
  std::filesystem::path writeGlb(const std::string& name = "model.glb") {
    const auto p = gltfScratch() / name;
    const std::string bytes = glbBytes();
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
};

inline std::filesystem::path writeText(const std::string& text, const std::string& name = "model.gltf") {
  const auto p = gltfScratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

inline Result<ModelAsset> importGltf(const std::filesystem::path& p, const ImportOptions& o = {}) {
  return makeGltfImporter()->import(p, o);
}

/// The error line of a failed import ("" when it succeeded).
inline std::string errorOf(const Result<ModelAsset>& r) { return r ? std::string() : r.error().str(); }

inline bool hasWarning(const ModelAsset& a, const std::string& part) {
  for (const auto& w : a.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace ossa::test
