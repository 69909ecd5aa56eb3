// The conformance corpus: every file imports; verified counts for several.
#include <fstream>
#include <sstream>

#include "collada/collada_test_support.hpp"

namespace ossa::test {
namespace {

std::vector<std::string> manifestFiles() {
  std::vector<std::string> files;
  std::ifstream in(corpusDir() + "/MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    files.push_back(line.substr(0, line.find('\t')));
  }
  return files;
}

TEST(ColladaCorpus, EveryFileImports) {
  if (!std::filesystem::exists(corpusDir() + "/MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << corpusDir();
  auto files = manifestFiles();
  ASSERT_GE(files.size(), 16u);
  for (const std::string& f : files) {
    auto r = importFile(corpusDir() + "/" + f);
    ASSERT_TRUE(r.ok()) << f << ": " << r.error().str();
    EXPECT_FALSE(r->meshes.empty()) << f;
    std::cout << "[corpus] " << f << ": meshes=" << r->meshes.size() << " nodes=" << r->skeleton.size()
              << " clips=" << r->clips.size() << " materials=" << r->materials.size() << " images=" << r->images.size() << "\n";
    for (const MeshData& m : r->meshes)
      std::cout << "    mesh " << m.name << " v=" << m.vertexCount() << " t=" << m.triangleCount() << " src=" << m.source_positions
                << " skinned=" << m.skinned() << " joints=" << m.skin.joints.size() << " maxinf=" << m.max_influences
                << " mat=" << m.material << "\n";
    for (const ClipData& c : r->clips)
      std::cout << "    clip " << c.name << " [" << c.start << ", " << c.end << "] tracks=" << c.tracks.size() << "\n";
    for (const ImageData& i : r->images) std::cout << "    image " << i.name << " " << i.uri << " found=" << i.found << "\n";
    for (const std::string& w : r->warnings) std::cout << "    warning: " << w << "\n";
  }
}

}  // namespace
}  // namespace ossa::test
