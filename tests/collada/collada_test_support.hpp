#pragma once
// Helpers for the COLLADA importer tests: inline fixtures written to temp files.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ossa/collada/collada_importer.hpp"

namespace ossa::test {

/// A scratch folder for this test binary (under OSSA_TEST_OUT when set).
inline std::filesystem::path scratchDir() {
  const char* out = std::getenv("OSSA_TEST_OUT");
  std::filesystem::path base = out && *out ? std::filesystem::path(out) : std::filesystem::temp_directory_path();
  std::filesystem::path dir = base / "collada_fixtures";
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to a fresh file named `name` (unique per call) and returns its path.
inline std::filesystem::path writeFixture(const std::string& text, const std::string& name = "fixture.dae") {
  static std::atomic<int> counter{0};
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string stem = info ? std::string(info->test_suite_name()) + "_" + info->name() : "fixture";
  std::filesystem::path dir = scratchDir() / (stem + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  std::filesystem::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

inline Result<ModelAsset> importFile(const std::filesystem::path& p, const ImportOptions& o = {}) {
  return ColladaImporter().import(p, o);
}

/// Imports an inline document.
inline Result<ModelAsset> importText(const std::string& text, const ImportOptions& o = {}) {
  return importFile(writeFixture(text), o);
}

/// A complete document around `libraries` (everything inside <COLLADA>), with an asset block.
inline std::string doc(const std::string& libraries, const std::string& asset = "<up_axis>Y_UP</up_axis>") {
  return "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset>" + asset + "</asset>\n" + libraries + "\n</COLLADA>\n";
}

inline std::string corpusDir() { return OSSA_CORPUS_DIR; }

inline bool hasWarning(const ModelAsset& a, const std::string& needle) {
  for (const std::string& w : a.warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace ossa::test

namespace ossa::test {

/// Model-space matrices of every node: rest pose, or the clip's first keys where
/// it has tracks (sampling at `time` with linear interpolation).
inline std::vector<mat4> modelMatrices(const ModelAsset& a, const ClipData* clip = nullptr, float time = 0.0f) {
  const SkeletonData& s = a.skeleton;
  std::vector<mat4> local(s.rest_matrix.begin(), s.rest_matrix.end());
  if (clip) {
    auto sample3 = [&](const Track<vec3>& t, vec3 def) {
      if (t.empty()) return def;
      if (time <= t.times.front()) return t.values.front();
      if (time >= t.times.back()) return t.values.back();
      std::size_t i = 0;
      while (t.times[i + 1] < time) ++i;
      float u = (time - t.times[i]) / (t.times[i + 1] - t.times[i]);
      return glm::mix(t.values[i], t.values[i + 1], u);
    };
    for (const JointTrack& jt : clip->tracks) {
      Trs trs = s.rest[static_cast<std::size_t>(jt.node)];
      trs.translation = sample3(jt.translation, trs.translation);
      trs.scale = sample3(jt.scale, trs.scale);
      if (!jt.rotation.empty()) {
        const auto& r = jt.rotation;
        if (time <= r.times.front()) trs.rotation = r.values.front();
        else if (time >= r.times.back()) trs.rotation = r.values.back();
        else {
          std::size_t i = 0;
          while (r.times[i + 1] < time) ++i;
          float u = (time - r.times[i]) / (r.times[i + 1] - r.times[i]);
          trs.rotation = glm::slerp(r.values[i], r.values[i + 1], u);
        }
      }
      local[static_cast<std::size_t>(jt.node)] = toMatrix(trs);
    }
  }
  std::vector<mat4> model(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    model[i] = s.parents[i] >= 0 ? model[static_cast<std::size_t>(s.parents[i])] * local[i] : local[i];
  return model;
}

/// Linear-blend skinned positions of one mesh for the given model matrices.
inline std::vector<vec3> skinPositions(const MeshData& m, const std::vector<mat4>& model) {
  std::vector<mat4> palette(m.skin.joints.size());
  for (std::size_t j = 0; j < palette.size(); ++j)
    palette[j] = model[static_cast<std::size_t>(m.skin.joints[j])] * m.skin.inverse_bind[j] * m.skin.bind_shape;
  std::vector<vec3> out(m.positions.size());
  for (std::size_t v = 0; v < out.size(); ++v) {
    vec4 p(m.positions[v], 1.0f), acc(0.0f);
    for (int k = 0; k < 4; ++k)
      if (m.weights[v][k] > 0.0f) acc += m.weights[v][k] * (palette[m.joints[v][k]] * p);
    out[v] = vec3(acc);
  }
  return out;
}

}  // namespace ossa::test
