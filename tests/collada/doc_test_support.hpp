#pragma once
// A loaded COLLADA Doc (the importer's internal document) from text, for unit
// tests of the importer's pieces (the id index, numbers from element text).
#include <memory>
#include <string>

#include "collada/collada_test_support.hpp"
#include "collada_internal.hpp"

namespace ossa::test {

/// The text written to a scratch file and loaded (loadDocument: buffer, XML, ids).
struct LoadedDoc {
  collada::Doc doc;
  ImportOptions options;
  Status status;
  explicit LoadedDoc(const std::string& text, const std::string& name = "unit.dae", int threads = 1) {
    options.parse_threads = threads;
    doc.file = writeFixture(text, name);
    doc.options = &options;
    status = collada::loadDocument(doc);
  }
  /// The first element named `name` anywhere under <COLLADA>.
  pugi::xml_node find(const char* name) const {
    return doc.root.find_node([name](pugi::xml_node n) { return std::strcmp(n.name(), name) == 0; });
  }
};

}  // namespace ossa::test
