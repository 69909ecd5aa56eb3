#pragma once
// A box filter that shrinks an RGBA8 image while it is decoded: rows go in one
// at a time, top to bottom, and only the output plus one row of 64-bit sums is
// held, so an image bomb costs its output size, not its declared size.
// Colour is averaged straight (not weighted by alpha); a flat image stays flat.
#include <cstdint>
#include <vector>

namespace ossa::detail {

/// The size an image of `width`x`height` is shrunk to so that neither side
/// exceeds `max_size` (aspect kept, each side at least 1). Unchanged when it fits
/// or when `max_size` <= 0.
struct Extent {
  int width = 0;
  int height = 0;
};
Extent fitWithin(int width, int height, int max_size);

class BoxDownscaler {
 public:
  /// Source `src_width`x`src_height` into `out_width`x`out_height`: out_width no
  /// larger than src_width; a larger out_height repeats rows (nearest).
  /// Allocates the output and the sums; throws std::bad_alloc.
  BoxDownscaler(int src_width, int src_height, int out_width, int out_height);
  /// Adds the next source row (src_width RGBA8 pixels).
  void addRow(const std::uint8_t* rgba);
  /// The output, width * height * 4 bytes; complete after src_height rows.
  std::vector<std::uint8_t>& pixels() { return out_; }

 private:
  void flushRow(int first, int end);  ///< writes output rows [first, end) from the sums
  int src_w_, src_h_, out_w_, out_h_;
  int next_src_row_ = 0;
  int rows_in_sum_ = 0;
  std::vector<int> column_of_;            ///< output column of each source column
  std::vector<std::uint32_t> per_column_;  ///< source columns per output column
  std::vector<std::uint64_t> sums_;       ///< out_w * 4 running sums of the current output row
  std::vector<std::uint8_t> out_;
};

}  // namespace ossa::detail
