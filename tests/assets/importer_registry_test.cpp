#include "ossa/assets/importer.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>

#include "assets/temp_dir.hpp"
#include "support/privileges.hpp"

namespace ossa {
namespace {

/// A fake format: sniffs a magic prefix, claims extensions, returns a named mesh.
class FakeImporter final : public Importer {
 public:
  FakeImporter(std::string name, std::string magic, std::vector<std::string> exts, int* destroyed = nullptr)
      : name_(std::move(name)), magic_(std::move(magic)), exts_(std::move(exts)), destroyed_(destroyed) {}
  ~FakeImporter() override {
    if (destroyed_ != nullptr) ++*destroyed_;
  }
  std::string_view name() const override { return name_; }
  std::vector<std::string> extensions() const override { return exts_; }
  bool sniff(std::string_view head) const override { return !magic_.empty() && head.starts_with(magic_); }
  Result<ModelAsset> import(const std::filesystem::path& path, const ImportOptions&) const override {
    if (fail_) return makeError(Errc::parse, "fake failure");
    ModelAsset a;
    MeshData m;
    m.name = name_ + ":" + path.filename().string();
    if (inconsistent_) m.indices = {0, 1, 2};  // triangles over vertices the mesh does not have
    a.meshes.push_back(m);
    return a;
  }
  bool fail_ = false;
  bool inconsistent_ = false;  ///< return an asset that does not validate

 private:
  std::string name_, magic_;
  std::vector<std::string> exts_;
  int* destroyed_;
};

ImporterRegistry makeRegistry() {
  ImporterRegistry r;
  r.add(std::make_unique<FakeImporter>("alpha", "ALPHA", std::vector<std::string>{".alp"}));
  r.add(std::make_unique<FakeImporter>("beta", "BETA", std::vector<std::string>{".bet", ".dae"}));
  return r;
}

TEST(ImporterRegistry, ListsImportersInOrder) {
  auto r = makeRegistry();
  auto list = r.importers();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]->name(), "alpha");
  EXPECT_EQ(list[1]->name(), "beta");
}

TEST(ImporterRegistry, SniffWinsOverExtension) {
  test::TempDir dir;
  auto r = makeRegistry();
  // Content says BETA although the extension says alpha.
  auto p = dir.write("model.alp", "BETA file content");
  auto found = r.find(p);
  ASSERT_TRUE(found.ok()) << found.error().str();
  EXPECT_EQ((*found)->name(), "beta");
}

TEST(ImporterRegistry, FallsBackToExtensionCaseInsensitively) {
  test::TempDir dir;
  auto r = makeRegistry();
  auto p = dir.write("MODEL.DAE", "no magic here");
  auto found = r.find(p);
  ASSERT_TRUE(found.ok()) << found.error().str();
  EXPECT_EQ((*found)->name(), "beta");
}

TEST(ImporterRegistry, SniffSeesOnlyTheHead) {
  test::TempDir dir;
  auto r = makeRegistry();
  std::string content(4096, ' ');
  content += "ALPHA";  // beyond the first 4 KiB
  auto p = dir.write("late.txt", content);
  auto found = r.find(p);
  ASSERT_FALSE(found.ok());
  EXPECT_EQ(found.error().code, Errc::unsupported);
}

TEST(ImporterRegistry, NoImporterIsUnsupported) {
  test::TempDir dir;
  auto r = makeRegistry();
  auto p = dir.write("thing.xyz", "hello");
  auto found = r.find(p);
  ASSERT_FALSE(found.ok());
  EXPECT_EQ(found.error().code, Errc::unsupported);
  EXPECT_NE(found.error().message.find("no importer for"), std::string::npos) << found.error().message;
  EXPECT_EQ(found.error().file, p.string());
}

TEST(ImporterRegistry, EmptyRegistryIsUnsupported) {
  test::TempDir dir;
  ImporterRegistry r;
  auto p = dir.write("a.dae", "x");
  auto res = r.import(p);
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error().code, Errc::unsupported);
}

TEST(ImporterRegistry, DirectoryIsAnIoError) {
  test::TempDir dir;
  auto r = makeRegistry();
  std::filesystem::create_directory(dir / "folder.dae");
  auto res = r.import(dir / "folder.dae");
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error().code, Errc::io);
  EXPECT_NE(res.error().message.find("is a directory"), std::string::npos) << res.error().message;
  EXPECT_EQ(res.error().file, (dir / "folder.dae").string());
}

TEST(ImporterRegistry, EmptyFileIsAParseError) {
  test::TempDir dir;
  auto r = makeRegistry();
  auto p = dir.write("empty.dae", "");
  auto res = r.import(p);
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error().code, Errc::parse);
  EXPECT_NE(res.error().message.find("empty file"), std::string::npos) << res.error().message;
  EXPECT_EQ(res.error().file, p.string());
}

TEST(ImporterRegistry, MissingFileIsAnIoError) {
  test::TempDir dir;
  auto r = makeRegistry();
  auto res = r.import(dir / "missing.dae");
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error().code, Errc::io);
  EXPECT_EQ(res.error().file, (dir / "missing.dae").string());
}

TEST(ImporterRegistry, UnreadableFileIsAnIoError) {
  test::TempDir dir;
  auto r = makeRegistry();
  auto p = dir.write("secret.dae", "BETA");
  ::chmod(p.c_str(), 0);
  test::WithoutFileOverride as_a_user;  // root too: no permission override
  ASSERT_TRUE(as_a_user.ok()) << as_a_user.error();
  auto res = r.import(p);
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error().code, Errc::io);
  ::chmod(p.c_str(), 0600);
}

TEST(ImporterRegistry, ImportRunsThePickedImporter) {
  test::TempDir dir;
  auto r = makeRegistry();
  auto p = dir.write("a.alp", "ALPHA!");
  auto res = r.import(p);
  ASSERT_TRUE(res.ok()) << res.error().str();
  ASSERT_EQ(res->meshes.size(), 1u);
  EXPECT_EQ(res->meshes[0].name, "alpha:a.alp");
  EXPECT_EQ(res->format, "alpha");
  EXPECT_EQ(res->path, p);
}

TEST(ImporterRegistry, ImporterErrorsCarryTheFile) {
  test::TempDir dir;
  ImporterRegistry r;
  auto fake = std::make_unique<FakeImporter>("bad", "BAD", std::vector<std::string>{});
  fake->fail_ = true;
  r.add(std::move(fake));
  auto p = dir.write("x.bad", "BAD");
  auto res = r.import(p);
  ASSERT_FALSE(res.ok());
  EXPECT_EQ(res.error().code, Errc::parse);
  EXPECT_EQ(res.error().file, p.string());
}

TEST(ImporterRegistry, ValidatesEveryPluginsAsset) {
  test::TempDir dir;
  ImporterRegistry r;
  auto fake = std::make_unique<FakeImporter>("sloppy", "SLOP", std::vector<std::string>{});
  fake->inconsistent_ = true;
  r.add(std::move(fake));
  auto p = dir.write("x.slop", "SLOP");
  auto res = r.import(p);
  ASSERT_FALSE(res.ok()) << "an asset that fails validate() never leaves the registry";
  EXPECT_EQ(res.error().code, Errc::invalid_data);
  EXPECT_EQ(res.error().file, p.string());
  EXPECT_NE(res.error().message.find("the sloppy importer returned inconsistent data"), std::string::npos) << res.error().message;
  EXPECT_NE(res.error().message.find("index[0] = 0 is out of range"), std::string::npos) << res.error().message;
}

TEST(ImporterRegistry, OwnsAndDestroysImporters) {
  int destroyed = 0;
  {
    ImporterRegistry r;
    r.add(std::make_unique<FakeImporter>("a", "A", std::vector<std::string>{}, &destroyed));
    ImporterRegistry moved = std::move(r);
    EXPECT_EQ(moved.importers().size(), 1u);
    EXPECT_EQ(destroyed, 0);
  }
  EXPECT_EQ(destroyed, 1);
}

TEST(ImporterRegistry, LoadModuleMissingFile) {
  test::TempDir dir;
  ImporterRegistry r;
  auto st = r.loadModule(dir / "no_such_plugin.so");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::io);
  EXPECT_EQ(st.error().file, (dir / "no_such_plugin.so").string());
  EXPECT_TRUE(r.importers().empty());
}

TEST(ImporterRegistry, LoadModuleNotALibrary) {
  test::TempDir dir;
  ImporterRegistry r;
  auto p = dir.write("fake.so", "this is not an ELF file");
  auto st = r.loadModule(p);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::io);
  EXPECT_TRUE(r.importers().empty());
}

TEST(ImporterRegistry, LoadModuleWithoutTheSymbol) {
  // libm is a real shared library that does not export ossa_create_importer.
  std::filesystem::path libm;
  for (const char* c : {"/lib/x86_64-linux-gnu/libm.so.6", "/usr/lib/x86_64-linux-gnu/libm.so.6", "/lib64/libm.so.6",
                        "/usr/lib/libm.so.6", "/lib/aarch64-linux-gnu/libm.so.6"})
    if (std::filesystem::exists(c)) libm = c;
  if (libm.empty()) GTEST_SKIP() << "no libm.so.6 found";
  ImporterRegistry r;
  auto st = r.loadModule(libm);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, Errc::not_found);
  EXPECT_NE(st.error().message.find(kCreateImporterSymbol), std::string::npos) << st.error().message;
  EXPECT_TRUE(r.importers().empty());
}

}  // namespace
}  // namespace ossa
