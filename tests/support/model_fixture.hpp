#pragma once
// Loading models for tests: the sample character and corpus files.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ossa/anim/skinning_job.hpp"
#include "ossa/assets/importer.hpp"
#include "ossa/collada/collada_importer.hpp"
#include "ossa/render/model_resources.hpp"

namespace ossa::test {

inline std::filesystem::path sampleCharacter() { return std::filesystem::path(OSSA_SOURCE_DIR) / "assets/character.dae"; }
inline std::filesystem::path corpus(const std::string& rel) { return std::filesystem::path(OSSA_CORPUS_DIR) / rel; }

inline Result<ModelAsset> importFile(const std::filesystem::path& p) {
  ImporterRegistry r;
  r.add(makeColladaImporter());
  return r.import(p);
}

/// CPU reference skinning of one mesh with a palette: positions (and normals when asked).
inline std::vector<vec3> cpuSkin(const MeshData& m, std::span<const mat4> palette, std::vector<vec3>* normals = nullptr) {
  std::vector<vec3> pos(m.positions.size()), nrm(m.normals.size());
  anim::SkinningJob job = anim::SkinningJob::forMesh(m);
  job.palette = palette;
  job.out_positions = pos;
  job.out_normals = nrm;
  EXPECT_TRUE(job.run()) << "SkinningJob rejected mesh " << m.name;
  if (normals) *normals = std::move(nrm);
  return pos;
}

}  // namespace ossa::test
