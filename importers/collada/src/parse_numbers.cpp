// Number parsing on character ranges (parse_numbers.hpp).
#include "parse_numbers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>
#include <thread>
#include <vector>

namespace ossa::collada::numbers {
namespace {

/// The most common float of all, "[-]d{0,7}[.d{0,7}]" followed by whitespace
/// or the end of the text, in two word reads: the value is exact in double
/// (below 10^14, divided by at most 10^7), so its rounding to float is correct
/// unless it falls on a float midpoint. nullptr for anything else (then the
/// general parser runs). p..p+17 must be readable.
inline const char* parseFloatShort(const char* p, const char* end, float& v) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
  const bool negative = *p == '-';
  p += negative;
  const Digits8 whole = digits8(p);
  if (whole.count == 8) return nullptr;
  p += whole.count;
  Digits8 frac{0, 0};
  if (*p == '.') {
    frac = digits8(p + 1);
    if (frac.count == 8) return nullptr;
    p += 1 + frac.count;
  }
  if (whole.count + frac.count == 0) return nullptr;
  if (p < end && !isSpace(*p)) return nullptr;  // an exponent, a comma, junk: the general parser decides
  if (p > end) return nullptr;
  const double d = (static_cast<double>(whole.value) * kPow10[frac.count] + frac.value) / kPow10[frac.count];
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  if (d != 0.0 && (bits & 0x1fffffffu) == 0x10000000u) return nullptr;
  v = static_cast<float>(negative ? -d : d);
  return p;
}

/// The common case of a float, "[-]digits[.digits][e[+-]digits]" with at most
/// 19 significant digits and a mantissa below 2^53 scaled by at most 10^22:
/// then m * 10^e (or m / 10^-e) in double is the correctly rounded double
/// (Clinger's fast path), and rounding that double to float is correct unless
/// it falls exactly on a midpoint between two floats (then: nullptr, and the
/// caller uses std::from_chars). nullptr too for anything else. The result is
/// always finite (below 2^53 * 10^22).
inline const char* parseFloatFast(const char* s, const char* end, const char* limit, float& v) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* p = s;
  const bool negative = p < end && *p == '-';
  if (negative) ++p;
  std::uint64_t mantissa = 0;
  int digits = 0, exponent = 0;
  const char* intStart = p;
  p = digitRun(p, end, limit, mantissa, digits);
  bool any = p != intStart;
  if (p < end && *p == '.') {
    ++p;
    const char* fracStart = p;
    p = digitRun(p, end, limit, mantissa, digits);
    exponent -= static_cast<int>(p - fracStart);
    any = any || p != fracStart;
  }
  if (!any || digits > 19) return nullptr;
  if (p < end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool expNegative = false;
    if (p < end && (*p == '+' || *p == '-')) expNegative = *p++ == '-';
    const char* expStart = p;
    int e = 0;
    while (p < end && isDigit(*p) && e < 10000) e = e * 10 + (*p++ - '0');
    if (p == expStart || (p < end && isDigit(*p))) return nullptr;
    exponent += expNegative ? -e : e;
  }
  if (mantissa > (std::uint64_t(1) << 53) || exponent < -22 || exponent > 22) return nullptr;
  double d = static_cast<double>(mantissa);
  d = exponent < 0 ? d / kPow10[-exponent] : d * kPow10[exponent];
  // A float midpoint has a 25-bit significand: the low 28 bits of the double's are 1 followed by zeros.
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  if (d != 0.0 && (bits & 0x1fffffffu) == 0x10000000u) return nullptr;
  v = static_cast<float>(negative ? -d : d);
  return p;
}

/// Any float std::from_chars reads (the general path).
const char* parseFloatPlain(const char* s, const char* end, const char* limit, float& v) {
  if (const char* fast = parseFloatFast(s, end, limit, v); fast && (fast == end || isSpace(*fast))) return fast;
  auto [ptr, ec] = std::from_chars(s, end, v);
  if (ec == std::errc::result_out_of_range) {
    // Underflow reads as 0, overflow as infinite (then reported): strtod tells
    // which, on a bounded copy of the token (a rare path).
    char tmp[128];
    std::size_t n = 0;
    while (s + n < end && !isSpace(s[n]) && n + 1 < sizeof(tmp)) tmp[n] = s[n], ++n;
    tmp[n] = '\0';
    char* stop = nullptr;
    double d = std::strtod(tmp, &stop);
    v = std::abs(d) > 3.4e38 ? (d > 0 ? HUGE_VALF : -HUGE_VALF) : static_cast<float>(d);
  } else if (ec != std::errc()) {
    return nullptr;
  }
  return ptr;
}

}  // namespace

/// One float; `comma` is set when the number used a decimal comma ("1,5", as some
/// FBX-based exporters in comma locales write), which is read as a decimal point.
const char* parseFloat(const char* p, const char* end, const char* limit, float& v, bool& comma) {
  const char* s = p;
  if (*s == '+') ++s;
  const char* ptr = parseFloatPlain(s, end, limit, v);
  if (!ptr) return nullptr;
  if (ptr < end && *ptr == ',') {
    char tmp[64];
    std::size_t n = 0;
    const char* q = s;
    while (q < end && !isSpace(*q) && n < sizeof(tmp)) tmp[n++] = (*q == ',') ? '.' : *q, ++q;
    if (n == sizeof(tmp) || std::count(tmp, tmp + n, '.') != 1) return nullptr;
    const char* r = parseFloatPlain(tmp, tmp + n, tmp + n, v);
    if (r != tmp + n) return nullptr;
    comma = true;
    return q;
  }
  if (ptr < end && !isSpace(*ptr)) return nullptr;
  return ptr;
}

/// One integer (optional sign) followed by whitespace or the end. Up to 18
/// digits are accumulated directly (they cannot overflow); longer numbers go
/// through std::from_chars, which reports out-of-range values.
const char* parseInt(const char* p, const char* end, const char* limit, std::int64_t& v) {
  const char* s = p;
  bool negative = false;
  if (*s == '+' || *s == '-') negative = *s++ == '-';
  const char* digitsStart = s;
  std::uint64_t x = 0;
  int digits = 0;
  s = digitRun(s, end, limit, x, digits);
  if (s == digitsStart) return nullptr;
  if (digits > 18) {  // 19 digits or more: the careful path
    auto [ptr, ec] = std::from_chars(negative ? digitsStart - 1 : digitsStart, end, v);
    if (ec != std::errc()) return nullptr;
    s = ptr;
  } else {
    v = negative ? -static_cast<std::int64_t>(x) : static_cast<std::int64_t>(x);
  }
  if (s < end && !isSpace(*s)) return nullptr;
  return s;
}

Scan scanFloats(const char* p, const char* end, const char* limit, float* out, std::size_t cap) {
  Scan s;
  std::size_t n = 0;
  while (true) {
    while (isSpace(*p) && p < end) ++p;
    if (p >= end || n == cap) break;
    // parseFloatShort checks the separator itself; parseFloatFast leaves it to us.
    const char* next = limit - p >= 17 ? parseFloatShort(p, end, out[n]) : nullptr;
    if (!next) {
      next = parseFloatFast(p, end, limit, out[n]);
      if (!next || (next < end && !isSpace(*next))) {  // anything but the plain form: the general path
        next = parseFloat(p, end, limit, out[n], s.comma);
        if (!next || !std::isfinite(out[n])) {
          s.bad = p;
          s.nonfinite = next != nullptr;
          break;
        }
      }
    }
    ++n;
    p = next;
  }
  s.count = n;
  s.stop = p;
  return s;
}

Scan scanInts(const char* p, const char* end, const char* limit, std::int64_t* out, std::size_t cap) {
  Scan s;
  std::size_t n = 0;
  while (true) {
    while (isSpace(*p) && p < end) ++p;
    if (p >= end || n == cap) break;
    if (limit - p >= 8) {  // the usual index: up to 7 digits and a separator, in one word read
      const Digits8 d = digits8(p);
      const char* q = p + d.count;
      if (d.count > 0 && d.count < 8 && (q >= end || isSpace(*q))) {
        out[n++] = d.value;
        p = q;
        continue;
      }
    }
    const char* next = parseInt(p, end, limit, out[n]);
    if (!next) {
      s.bad = p;
      break;
    }
    p = next;
    ++n;
  }
  s.count = n;
  s.stop = p;
  return s;
}

void splitAtSpaces(const char* p, const char* end, std::size_t pieces, const char** bounds) {
  bounds[0] = p;
  const std::size_t length = static_cast<std::size_t>(end - p);
  for (std::size_t i = 1; i < pieces; ++i) {
    const char* c = std::max(bounds[i - 1], p + length / pieces * i);
    while (c < end && !isSpace(*c)) ++c;  // the token under the cut belongs to the piece before
    bounds[i] = c;
  }
  bounds[pieces] = end;
}

namespace {

/// Parses [p, end) in pieces on `threads` threads, each into its own room of
/// `out` (maxValues of its piece), then closes the gaps (values are moved down,
/// in order). The earliest piece with a bad token ends the result there.
template <typename T, typename ScanFn>
Scan parallelScan(const char* p, const char* end, const char* limit, T* out, unsigned threads, std::size_t min_parallel,
                  ScanFn scan) {
  constexpr unsigned kMaxPieces = 8;
  const std::size_t pieces = std::clamp<std::size_t>(threads, 1, kMaxPieces);
  if (pieces == 1 || static_cast<std::size_t>(end - p) < min_parallel) return scan(p, end, limit, out, maxValues(p, end));
  const char* bounds[kMaxPieces + 1];
  splitAtSpaces(p, end, pieces, bounds);
  T* room[kMaxPieces];
  Scan part[kMaxPieces];
  room[0] = out;
  for (std::size_t i = 1; i < pieces; ++i) room[i] = room[i - 1] + maxValues(bounds[i - 1], bounds[i]);
  auto run = [&](std::size_t i) {
    // Every piece may read words up to the text's limit: a run of digits stops at the whitespace that ends a piece.
    part[i] = scan(bounds[i], bounds[i + 1], limit, room[i], maxValues(bounds[i], bounds[i + 1]));
  };
  std::vector<std::thread> helpers;
  helpers.reserve(pieces - 1);
  std::size_t started = 1;
  try {
    for (; started < pieces; ++started) helpers.emplace_back(run, started);
  } catch (const std::system_error&) {  // no thread to be had: the rest run here
  }
  run(0);
  for (std::size_t i = started; i < pieces; ++i) run(i);
  for (std::thread& t : helpers) t.join();
  Scan total;
  for (std::size_t i = 0; i < pieces; ++i) {
    if (room[i] != out + total.count) std::memmove(out + total.count, room[i], part[i].count * sizeof(T));
    total.count += part[i].count;
    total.comma = total.comma || part[i].comma;
    total.stop = part[i].stop;
    if (part[i].bad) {
      total.bad = part[i].bad;
      total.nonfinite = part[i].nonfinite;
      break;
    }
  }
  return total;
}

}  // namespace

Scan parseFloatsParallel(const char* p, const char* end, const char* limit, float* out, unsigned threads, std::size_t min_parallel) {
  return parallelScan(p, end, limit, out, threads, min_parallel,
                      [](const char* a, const char* b, const char* l, float* o, std::size_t c) { return scanFloats(a, b, l, o, c); });
}

Scan parseIntsParallel(const char* p, const char* end, const char* limit, std::int64_t* out, unsigned threads,
                       std::size_t min_parallel) {
  return parallelScan(p, end, limit, out, threads, min_parallel,
                      [](const char* a, const char* b, const char* l, std::int64_t* o, std::size_t c) { return scanInts(a, b, l, o, c); });
}

}  // namespace ossa::collada::numbers
