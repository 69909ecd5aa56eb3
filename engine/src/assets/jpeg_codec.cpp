#include "assets/jpeg_codec.hpp"

#include "assets/image_downscale.hpp"

// jpeglib.h needs FILE and size_t declared first.
#include <cstdio>
#include <jerror.h>
#include <jpeglib.h>

#include <csetjmp>
#include <cstring>
#include <new>
#include <optional>
#include <string>
#include <vector>

namespace ossa::detail {
namespace {

/// More scans than any encoder writes (progressive JPEGs use about 10): a
/// crafted file with thousands of tiny scans would otherwise take minutes.
constexpr int kMaxScans = 1000;

/// libjpeg's error manager, extended with where to jump on an error: libjpeg's
/// default error_exit() calls exit(). Every libjpeg call that may fail runs in
/// a function that set `jump` itself and holds no object with a destructor.
struct ErrorManager {
  jpeg_error_mgr mgr;  // first: libjpeg hands back a jpeg_error_mgr*
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void onError(j_common_ptr c) {
  auto* e = reinterpret_cast<ErrorManager*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

/// A warning (level < 0) is corrupt data libjpeg would paper over, a truncated
/// file above all ("Premature end of JPEG file"): an error here. Stray bytes
/// between markers, which many encoders leave and which lose no pixel, pass.
void onMessage(j_common_ptr c, int level) {
  if (level < 0 && c->err->msg_code != JWRN_EXTRANEOUS_DATA) onError(c);
}

void onOutput(j_common_ptr) {}

void onProgress(j_common_ptr c) {
  auto* d = reinterpret_cast<j_decompress_ptr>(c);
  if (d->input_scan_number > kMaxScans) {
    auto* e = reinterpret_cast<ErrorManager*>(c->err);
    std::snprintf(e->message, sizeof e->message, "more than %d scans", kMaxScans);
    std::longjmp(e->jump, 1);
  }
}

/// libjpeg's state and the file, freed on every path out of a scope.
struct Reader {
  jpeg_decompress_struct cinfo{};
  ErrorManager err{};
  jpeg_progress_mgr progress{};
  std::FILE* file = nullptr;
  bool created = false;
  Reader() = default;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() {
    if (created) jpeg_destroy_decompress(&cinfo);
    if (file != nullptr) std::fclose(file);
  }
  bool cmyk() const { return cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK; }
};

bool jpegFailure(const Reader& r, CodecFailure& f) {
  return fail(f, Errc::parse, std::string("cannot decode JPEG image: ") + r.err.message);
}

/// Opens the input and reads the header (markers up to the first scan).
bool openHeader(Reader& r, const JpegInput& in, CodecFailure& f) {
  if (in.path != nullptr) {
    r.file = std::fopen(in.path, "rb");
    if (r.file == nullptr) return fail(f, Errc::io, "cannot open image");
  }
  r.cinfo.err = jpeg_std_error(&r.err.mgr);
  r.err.mgr.error_exit = onError;
  r.err.mgr.emit_message = onMessage;
  r.err.mgr.output_message = onOutput;
  if (setjmp(r.err.jump)) return jpegFailure(r, f);
  jpeg_create_decompress(&r.cinfo);
  r.created = true;
  r.progress.progress_monitor = onProgress;
  r.cinfo.progress = &r.progress;
  if (r.file != nullptr)
    jpeg_stdio_src(&r.cinfo, r.file);
  else
    jpeg_mem_src(&r.cinfo, in.data, static_cast<unsigned long>(in.size));
  jpeg_read_header(&r.cinfo, TRUE);
  return true;
}

/// Asks for RGBA8 (CMYK as it is: convertCmyk) at the smallest n/8 DCT scale
/// that keeps the output at least `to`, and starts decompressing.
bool start(Reader& r, Extent to, CodecFailure& f) {
  if (setjmp(r.err.jump)) return jpegFailure(r, f);
  r.cinfo.out_color_space = r.cmyk() ? JCS_CMYK : JCS_EXT_RGBA;
  r.cinfo.scale_denom = 8;
  for (unsigned n = 1; n <= 8; ++n) {
    r.cinfo.scale_num = n;
    jpeg_calc_output_dimensions(&r.cinfo);
    if (r.cinfo.output_width >= JDIMENSION(to.width) && r.cinfo.output_height >= JDIMENSION(to.height)) break;
  }
  jpeg_start_decompress(&r.cinfo);
  return true;
}

/// One row of CMYK into RGBA8. Adobe's encoders (the APP14 marker) store the
/// inks inverted, 255 = none; others store them plain.
void convertCmyk(const std::uint8_t* s, std::size_t width, bool inverted, std::uint8_t* d) {
  for (std::size_t x = 0; x < width; ++x, s += 4, d += 4) {
    const unsigned k = inverted ? s[3] : 255u - s[3];
    for (int i = 0; i < 3; ++i) {
      const unsigned ink = inverted ? s[i] : 255u - s[i];
      d[i] = static_cast<std::uint8_t>((ink * k + 127u) / 255u);
    }
    d[3] = 255;
  }
}

/// Where the rows go: straight into `out` (full size), or through `scratch`
/// into `box`; CMYK rows are read into `cmyk` first. Plain pointers only, for start/readRows.
struct RowTargets {
  std::uint8_t* out = nullptr;
  std::uint8_t* scratch = nullptr;
  std::uint8_t* cmyk = nullptr;
  BoxDownscaler* box = nullptr;
};

bool readRows(Reader& r, const RowTargets& t, CodecFailure& f) {
  if (setjmp(r.err.jump)) return jpegFailure(r, f);
  const std::size_t width = r.cinfo.output_width;
  while (r.cinfo.output_scanline < r.cinfo.output_height) {
    const std::size_t y = r.cinfo.output_scanline;
    std::uint8_t* rgba = t.box != nullptr ? t.scratch : t.out + y * width * 4;
    JSAMPROW into = t.cmyk != nullptr ? t.cmyk : rgba;
    if (jpeg_read_scanlines(&r.cinfo, &into, 1) != 1) return fail(f, Errc::parse, "cannot decode JPEG image: no scanline read");
    if (t.cmyk != nullptr) convertCmyk(t.cmyk, width, r.cinfo.saw_Adobe_marker != FALSE, rgba);
    if (t.box != nullptr) t.box->addRow(rgba);
  }
  jpeg_finish_decompress(&r.cinfo);
  return true;
}

}  // namespace

bool hasJpegSignature(std::string_view head) {
  return head.size() >= 3 && static_cast<unsigned char>(head[0]) == 0xff && static_cast<unsigned char>(head[1]) == 0xd8 &&
         static_cast<unsigned char>(head[2]) == 0xff;
}

bool probeJpeg(const JpegInput& in, std::uint64_t max_pixels, ImageHeader& out, CodecFailure& f) {
  Reader r;
  if (!openHeader(r, in, f)) return false;
  if (!checkImageSize(r.cinfo.image_width, r.cinfo.image_height, 4, max_pixels, f)) return false;
  out.width = static_cast<int>(r.cinfo.image_width);
  out.height = static_cast<int>(r.cinfo.image_height);
  out.channels = r.cinfo.jpeg_color_space == JCS_GRAYSCALE ? 1 : 3;
  return true;
}

bool decodeJpeg(const JpegInput& in, std::uint64_t max_pixels, int max_size, DecodedImage& out, CodecFailure& f) {
  try {
    Reader r;
    if (!openHeader(r, in, f)) return false;
    // Checked before any pixel buffer exists (libjpeg's own are a few rows).
    if (!checkImageSize(r.cinfo.image_width, r.cinfo.image_height, 4, max_pixels, f)) return false;
    out.source_width = static_cast<int>(r.cinfo.image_width);
    out.source_height = static_cast<int>(r.cinfo.image_height);
    const Extent to = fitWithin(out.source_width, out.source_height, max_size);
    if (!start(r, to, f)) return false;
    const auto w = static_cast<int>(r.cinfo.output_width), h = static_cast<int>(r.cinfo.output_height);
    const bool shrink = w != to.width || h != to.height;
    std::vector<std::uint8_t> pixels(shrink ? 0 : static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    std::vector<std::uint8_t> scratch(shrink ? static_cast<std::size_t>(w) * 4 : 0);
    std::vector<std::uint8_t> cmyk(r.cmyk() ? static_cast<std::size_t>(w) * 4 : 0);
    std::optional<BoxDownscaler> box;
    if (shrink) box.emplace(w, h, to.width, to.height);
    const RowTargets targets{pixels.data(), scratch.data(), cmyk.empty() ? nullptr : cmyk.data(), box ? &*box : nullptr};
    if (!readRows(r, targets, f)) return false;
    out.width = to.width;
    out.height = to.height;
    out.channels = 4;
    out.pixels = shrink ? std::move(box->pixels()) : std::move(pixels);
    return true;
  } catch (const std::bad_alloc&) {
    return fail(f, Errc::out_of_memory, "out of memory decoding image");
  }
}

}  // namespace ossa::detail
