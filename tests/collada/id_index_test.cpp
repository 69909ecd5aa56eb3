// The importer's id index (importers/collada/src/id_index.cpp): every element
// with an id, the first of duplicates, '#' references, data arrays left out.
#include <gtest/gtest.h>

#include <string>

#include "collada/doc_test_support.hpp"

namespace ossa::test {
namespace {

TEST(ColladaIdIndex, FindsElementsByIdWithOrWithoutHash) {
  LoadedDoc d(doc("<library_geometries><geometry id=\"g1\" name=\"first\"/><geometry id=\"g2\"/></library_geometries>"));
  ASSERT_TRUE(d.status.ok()) << d.status.error().str();
  EXPECT_STREQ(d.doc.byId("g1").attribute("name").value(), "first");
  EXPECT_EQ(d.doc.byId("#g1"), d.doc.byId("g1"));
  EXPECT_STREQ(d.doc.byId("#g2").name(), "geometry");
  EXPECT_FALSE(d.doc.byId("g3"));
  EXPECT_FALSE(d.doc.byId(""));
  EXPECT_EQ(d.doc.idIndex("#nope"), collada::Doc::kNoId);
}

TEST(ColladaIdIndex, TheFirstOfDuplicateIdsWins) {
  LoadedDoc d(doc("<library_geometries><geometry id=\"g\" name=\"a\"/><geometry id=\"g\" name=\"b\"/></library_geometries>"));
  ASSERT_TRUE(d.status.ok());
  EXPECT_STREQ(d.doc.byId("g").attribute("name").value(), "a");
}

TEST(ColladaIdIndex, DataArraysAreNotIndexed) {
  LoadedDoc d(doc("<library_geometries><geometry id=\"g\"><mesh><source id=\"s\"><float_array id=\"arr\" count=\"1\">1</float_array>"
                  "</source></mesh></geometry></library_geometries>"));
  ASSERT_TRUE(d.status.ok());
  EXPECT_TRUE(d.doc.byId("s"));
  EXPECT_FALSE(d.doc.byId("arr")) << "a <source> reads its own array; arrays stay out of the index";
}

TEST(ColladaIdIndex, ManyIdsWithSharedPrefixesAllResolve) {
  // Long ids that differ only at the end (what exporters write), enough to grow the table several times.
  std::string nodes;
  for (int i = 0; i < 3000; ++i) nodes += "<node id=\"boyShape-skin-map-channel" + std::to_string(i) + "\"/>";
  LoadedDoc d(doc("<library_nodes>" + nodes + "</library_nodes>"));
  ASSERT_TRUE(d.status.ok());
  EXPECT_GE(d.doc.id_slots.size(), 2 * d.doc.ids.size()) << "the table stays at most half full";
  for (int i = 0; i < 3000; ++i) {
    const std::string id = "boyShape-skin-map-channel" + std::to_string(i);
    pugi::xml_node n = d.doc.byId("#" + id);
    ASSERT_TRUE(n) << id;
    EXPECT_EQ(n.attribute("id").value(), id);
  }
  EXPECT_FALSE(d.doc.byId("boyShape-skin-map-channel3000"));
}

TEST(ColladaIdIndex, RefNamesWhatIsWrong) {
  LoadedDoc d(doc("<library_visual_scenes><visual_scene id=\"vs\"><node id=\"n\"><instance_geometry url=\"#missing\"/>"
                  "<instance_geometry url=\"other.dae#g\"/><instance_geometry/><instance_node url=\"#n\"/></node></visual_scene>"
                  "</library_visual_scenes>"));
  ASSERT_TRUE(d.status.ok());
  pugi::xml_node missing = d.find("instance_geometry");
  auto r = d.doc.ref(missing, "url");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::not_found);
  EXPECT_NE(r.error().message.find("'#missing' names no element"), std::string::npos);
  auto external = d.doc.ref(missing.next_sibling(), "url");
  ASSERT_FALSE(external.ok());
  EXPECT_EQ(external.error().code, Errc::unsupported);
  auto absent = d.doc.ref(missing.next_sibling().next_sibling(), "url");
  ASSERT_FALSE(absent.ok());
  EXPECT_NE(absent.error().message.find("missing attribute 'url'"), std::string::npos);
  auto ok = d.doc.ref(d.find("instance_node"), "url");
  ASSERT_TRUE(ok.ok());
  EXPECT_STREQ(ok->name(), "node");
}

}  // namespace
}  // namespace ossa::test
