// libFuzzer target for the JPEG decoder (engine/src/assets/jpeg_codec.cpp),
// from memory: header probe, full decode, and a decode shrunk by DCT scaling
// and the box filter. Every input must come back as success or a failure with
// a message: no crash, no exit(), no sanitizer report. Built with OSSA_FUZZ=ON
// (scripts/fuzz.sh configures it); not in fuzz.sh's timed run, run it by hand:
//   build-fuzz/tests/fuzz/fuzz_jpeg -max_total_time=60
#include <cstddef>
#include <cstdint>

#include "assets/jpeg_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ossa::detail;
  const JpegInput in{nullptr, data, size};
  const std::uint64_t max_pixels = 1u << 22;  // 16 MiB of RGBA: keeps the fuzzer's memory small
  ImageHeader header;
  CodecFailure f;
  if (!probeJpeg(in, max_pixels, header, f)) return 0;
  DecodedImage full;
  (void)decodeJpeg(in, max_pixels, 0, full, f);
  DecodedImage small;
  (void)decodeJpeg(in, max_pixels, 1 + static_cast<int>(size % 97), small, f);
  return 0;
}
