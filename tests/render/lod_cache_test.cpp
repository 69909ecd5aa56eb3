// The levels of detail on disk: entries round-trip, a stale or corrupt entry is refused
// with a reason and rebuilt, the folder stays under its size, and the reader survives
// random damage (a mutation fuzzer over real entries, checksum fixed up so the checks
// behind it are reached too).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "ossa/render/lod_build.hpp"
#include "ossa/render/lod_cache.hpp"
#include "support/model_fixture.hpp"

namespace ossa {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const char* env = std::getenv("OSSA_TEST_OUT");
  const fs::path p = fs::path(env ? env : "test_out") / "lod_cache" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

struct Sample {
  std::shared_ptr<const ModelResources> model;
  const MeshData* mesh = nullptr;
  MeshLod lod;
  LodKey key;
};

const Sample& sample() {
  static const Sample s = [] {
    Sample out;
    auto asset = test::importFile(test::sampleCharacter());
    EXPECT_TRUE(asset.ok());
    out.model = *createModelResourcesCpu(std::move(*asset));
    out.mesh = out.model->parts[0].mesh.get();
    out.lod = buildMeshLod(*out.mesh);
    out.key = lodKey(*out.mesh, LodOptions{});
    return out;
  }();
  return s;
}

void expectSameChain(const MeshLod& a, const MeshLod& b) {
  EXPECT_EQ(a.levels, b.levels);
  EXPECT_EQ(a.first_welded, b.first_welded);
  EXPECT_EQ(a.gpu.indices, b.gpu.indices);
  EXPECT_EQ(a.gpu.vertex_order, b.gpu.vertex_order);
  ASSERT_EQ(a.gpu.levels.size(), b.gpu.levels.size());
  for (std::size_t k = 0; k < a.gpu.levels.size(); ++k) EXPECT_EQ(a.gpu.levels[k].count, b.gpu.levels[k].count);
  EXPECT_EQ(a.error, b.error);
  EXPECT_EQ(a.bind_error, b.bind_error);
  EXPECT_EQ(a.skin_margin, b.skin_margin);
}

TEST(LodCache, AnEntryRoundTripsAndAnotherMeshOrOptionsIsAnotherKey) {
  const Sample& s = sample();
  ASSERT_GT(s.lod.levels, 2);
  const std::string bytes = encodeLodEntry(s.key, s.mesh->positions.size(), s.lod);
  auto back = decodeLodEntry(bytes, s.key, s.mesh->positions.size(), s.mesh->indices.size() / 3);
  ASSERT_TRUE(back.ok()) << back.error().str();
  expectSameChain(*back, s.lod);

  MeshData moved = *s.mesh;
  moved.positions[7].x += 1e-4f;
  EXPECT_FALSE(lodKey(moved, LodOptions{}) == s.key) << "a moved vertex is another mesh";
  LodOptions coarser;
  coarser.ratio = 0.5f;
  EXPECT_FALSE(lodKey(*s.mesh, coarser) == s.key) << "other options make another chain";
  auto stale = decodeLodEntry(bytes, lodKey(moved, LodOptions{}), s.mesh->positions.size(), s.mesh->indices.size() / 3);
  ASSERT_FALSE(stale.ok());
  EXPECT_NE(stale.error().message.find("stale"), std::string::npos) << stale.error().message;
}

TEST(LodCache, StoresLoadsAndStaysUnderItsSize) {
  const Sample& s = sample();
  const fs::path dir = freshDir("store");
  const LodCache cache({dir, 1u << 30});
  auto none = cache.load(s.key, *s.mesh);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(*none) << "an empty folder has no entry";
  ASSERT_TRUE(cache.store(s.key, *s.mesh, s.lod).ok());
  auto hit = cache.load(s.key, *s.mesh);
  ASSERT_TRUE(hit.ok() && *hit) << (hit.ok() ? "no entry" : hit.error().str());
  expectSameChain(**hit, s.lod);

  // A folder bound to about one entry keeps the most recently used one.
  const std::uintmax_t one = fs::file_size(cache.pathOf(s.key));
  const LodCache small({dir, one + one / 2});
  fs::last_write_time(cache.pathOf(s.key), fs::file_time_type::clock::now() - std::chrono::hours(1));
  MeshData other = *s.mesh;
  other.positions[0].y += 0.01f;
  const LodKey other_key = lodKey(other, LodOptions{});
  ASSERT_TRUE(small.store(other_key, other, buildMeshLod(other)).ok());
  EXPECT_FALSE(fs::exists(small.pathOf(s.key))) << "the older entry goes";
  EXPECT_TRUE(fs::exists(small.pathOf(other_key)));
  std::uintmax_t total = 0;
  for (const auto& e : fs::directory_iterator(dir)) total += e.file_size();
  EXPECT_LE(total, one + one / 2);
}

TEST(LodCache, ACorruptEntryIsAWarningAndIsBuiltAnewAndReplaced) {
  const Sample& s = sample();
  const fs::path dir = freshDir("corrupt");
  const LodCacheOptions options{dir, 1u << 30};
  {
    LodBuild first(s.model, LodBuild::Mode::wait, {}, {}, options);
    ASSERT_TRUE(first.status().ok());
    EXPECT_EQ(first.cacheHits(), 0);
    EXPECT_TRUE(first.warnings().empty());
  }
  const fs::path entry = LodCache(options).pathOf(s.key);
  ASSERT_TRUE(fs::exists(entry));
  {
    std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.write("\x7f\x7f\x7f\x7f", 4);
  }
  LodBuild second(s.model, LodBuild::Mode::wait, {}, {}, options);
  ASSERT_TRUE(second.status().ok());
  EXPECT_EQ(second.cacheHits(), 0);
  ASSERT_EQ(second.warnings().size(), 1u);
  EXPECT_NE(second.warnings()[0].find("checksum"), std::string::npos) << second.warnings()[0];
  EXPECT_NE(second.warnings()[0].find(entry.filename().string()), std::string::npos) << "the warning names the file";
  expectSameChain(second.parts()[0], s.lod);
  LodBuild third(s.model, LodBuild::Mode::wait, {}, {}, options);
  EXPECT_EQ(third.cacheHits(), int(s.model->parts.size())) << "the rebuilt entry was written back";
  EXPECT_TRUE(third.warnings().empty());
  expectSameChain(third.parts()[0], s.lod);
}

/// Sets an entry's trailing checksum (FNV-1a 64 of the bytes before it, as the encoder
/// writes it) to match its mutated bytes.
void fixChecksum(std::string& bytes) {
  if (bytes.size() < 16) return;
  std::uint64_t a = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i + 8 < bytes.size(); ++i) a = (a ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ull;
  std::memcpy(bytes.data() + bytes.size() - 8, &a, 8);
}

TEST(LodCache, TheReaderSurvivesRandomDamage) {
  const Sample& s = sample();
  const std::string good = encodeLodEntry(s.key, s.mesh->positions.size(), s.lod);
  std::string fixed = good;
  fixChecksum(fixed);
  ASSERT_EQ(fixed, good) << "the test's checksum mirrors the encoder's";
  std::mt19937 rng(1234);
  int accepted = 0, refused = 0;
  for (int round = 0; round < 3000; ++round) {
    std::string bytes = good;
    const int kind = round % 4;
    if (kind == 0) bytes.resize(std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng));
    for (int n = std::uniform_int_distribution<int>(1, 8)(rng); n > 0 && !bytes.empty(); --n)
      bytes[std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng)] = char(rng());
    if (kind == 2) bytes.insert(bytes.size() - 8, std::string(std::size_t(rng() % 64), char(rng())));
    if (kind != 1) fixChecksum(bytes);  // past the checksum, into the checks behind it
    auto r = decodeLodEntry(bytes, s.key, s.mesh->positions.size(), s.mesh->indices.size() / 3);
    if (!r) {
      ++refused;
      EXPECT_NE(r.error().message.find("cache entry"), std::string::npos) << r.error().message;
      continue;
    }
    ++accepted;  // a mutation the checks cannot tell from a chain (an error value, an index): still a sound chain
    EXPECT_EQ(r->gpu.vertex_order.size(), s.mesh->positions.size());
    for (const std::uint32_t i : r->gpu.indices) ASSERT_LT(i, s.mesh->positions.size());
  }
  EXPECT_GT(refused, 2500) << "accepted " << accepted;
}

}  // namespace
}  // namespace ossa
