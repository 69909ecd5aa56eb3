#include "assets/image_downscale.hpp"

#include <algorithm>

namespace ossa::detail {
namespace {

/// The output row or column a source one falls in: floor(i * out / src).
int bucket(int i, int src, int out) {
  return static_cast<int>(static_cast<std::int64_t>(i) * out / src);
}

}  // namespace

Extent fitWithin(int width, int height, int max_size) {
  const int longest = std::max(width, height);
  if (max_size <= 0 || longest <= max_size) return {width, height};
  auto scaled = [&](int side) {
    return std::max(1, static_cast<int>(static_cast<std::int64_t>(side) * max_size / longest));
  };
  return {scaled(width), scaled(height)};
}

BoxDownscaler::BoxDownscaler(int src_width, int src_height, int out_width, int out_height)
    : src_w_(src_width), src_h_(src_height), out_w_(out_width), out_h_(out_height) {
  column_of_.resize(static_cast<std::size_t>(src_w_));
  per_column_.assign(static_cast<std::size_t>(out_w_), 0);
  for (int x = 0; x < src_w_; ++x) {
    column_of_[static_cast<std::size_t>(x)] = bucket(x, src_w_, out_w_);
    ++per_column_[static_cast<std::size_t>(column_of_[static_cast<std::size_t>(x)])];
  }
  sums_.assign(static_cast<std::size_t>(out_w_) * 4, 0);
  out_.assign(static_cast<std::size_t>(out_w_) * static_cast<std::size_t>(out_h_) * 4, 0);
}

void BoxDownscaler::addRow(const std::uint8_t* rgba) {
  if (next_src_row_ >= src_h_) return;
  for (int x = 0; x < src_w_; ++x) {
    std::uint64_t* s = &sums_[static_cast<std::size_t>(column_of_[static_cast<std::size_t>(x)]) * 4];
    const std::uint8_t* p = rgba + static_cast<std::size_t>(x) * 4;
    s[0] += p[0];
    s[1] += p[1];
    s[2] += p[2];
    s[3] += p[3];
  }
  ++rows_in_sum_;
  const int row = next_src_row_++;
  const int first = bucket(row, src_h_, out_h_);
  const int next = next_src_row_ == src_h_ ? out_h_ : bucket(next_src_row_, src_h_, out_h_);
  if (next != first) flushRow(first, next);
}

void BoxDownscaler::flushRow(int first, int end) {
  const std::size_t stride = static_cast<std::size_t>(out_w_) * 4;
  std::uint8_t* d = &out_[static_cast<std::size_t>(first) * stride];
  for (int ox = 0; ox < out_w_; ++ox) {
    const std::uint64_t n = static_cast<std::uint64_t>(per_column_[static_cast<std::size_t>(ox)]) * rows_in_sum_;
    for (int c = 0; c < 4; ++c) {
      std::uint64_t& s = sums_[static_cast<std::size_t>(ox) * 4 + c];
      d[static_cast<std::size_t>(ox) * 4 + c] = static_cast<std::uint8_t>(n == 0 ? 0 : (s + n / 2) / n);
      s = 0;
    }
  }
  // More output rows than source rows (an interlaced image's sampled pass): repeat.
  for (int oy = first + 1; oy < end; ++oy) std::copy(d, d + stride, &out_[static_cast<std::size_t>(oy) * stride]);
  rows_in_sum_ = 0;
}

}  // namespace ossa::detail
