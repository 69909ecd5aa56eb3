// libFuzzer target for the COLLADA importer.
//
// The importer's only entry point takes a path (it needs the model's folder to
// resolve image URIs), so each input is written to one in-memory file
// (memfd_create, no disk traffic) and imported through /proc/self/fd/N; when
// memfd is unavailable a temp file under $TMPDIR is used. Images are not
// decoded (load_images = false) and paths outside the model's folder stay
// refused, so fuzzed URIs never touch the host's files beyond a stat().
//
// The input file and the ModelAsset checks are in fuzz_support.hpp.
//
// Any outcome is fine (a ModelAsset or an Error); what must never happen is a
// crash, a sanitizer report, a hang (-timeout) or a huge allocation
// (-rss_limit_mb / -malloc_limit_mb).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "ossa/collada/collada_importer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ossa::fuzz::Sink sink("fuzz_collada.dae");
  static const ossa::ColladaImporter importer;
  static const ossa::ImportOptions options = [] {
    ossa::ImportOptions o;
    o.load_images = false;
    return o;
  }();
  sink.write(data, size);
  auto result = importer.import(sink.path, options);
  if (result) {
    ossa::fuzz::checkInvariants(*result);
  } else {
    (void)result.error().str();
  }
  return 0;
}
