#pragma once
// Number parsing of the COLLADA importer, on plain character ranges (no XML):
// whitespace-separated floats and integers straight from the file's text, the
// primitives eight digits at a time (SWAR), and the chunked parallel parse of a
// large text (docs/collada.md, "Numbers").
//
// Every range [p, end) may be read up to `limit` >= end (the buffer's padding:
// whole 8-byte words past a number); the text ends at a non-digit.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ossa::collada::numbers {

/// ' ', '\t', '\n' or '\r' (one compare and one bit test).
inline bool isSpace(char c) {
  constexpr std::uint64_t kSpaces = (1ull << ' ') | (1ull << '\t') | (1ull << '\n') | (1ull << '\r');
  const auto u = static_cast<unsigned char>(c);
  return u <= ' ' && ((kSpaces >> u) & 1u);
}
inline bool isDigit(char c) { return static_cast<unsigned>(c - '0') < 10u; }


inline constexpr std::uint64_t kPow10Int[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};

/// The leading decimal digits (at most 8) of the 8 bytes at p: how many, and
/// their value. p..p+8 must be readable.
struct Digits8 {
  int count;
  std::uint32_t value;
};
inline Digits8 digits8(const char* p) {
  std::uint64_t x;
  std::memcpy(&x, p, sizeof x);
  // A byte is a digit when its high nibble is 3 and adding 6 keeps it 3. Carries
  // and borrows only travel towards later bytes, past the first non-digit.
  const std::uint64_t other = ((x & 0xF0F0F0F0F0F0F0F0u) ^ 0x3030303030303030u) |
                              (((x + 0x0606060606060606u) & 0xF0F0F0F0F0F0F0F0u) ^ 0x3030303030303030u);
  const int n = other ? __builtin_ctzll(other) / 8 : 8;
  if (n == 0) return {0, 0};
  // The n digits as the low end of an 8-digit number: zeros shifted in before them.
  std::uint64_t d = (x - 0x3030303030303030u) << (8 * (8 - n));
  d = d * 10 + (d >> 8);  // byte pairs hold two-digit values
  d = (((d & 0x000000FF000000FFu) * (100 + (1000000ull << 32))) + (((d >> 16) & 0x000000FF000000FFu) * (1 + (10000ull << 32)))) >> 32;
  return {n, static_cast<std::uint32_t>(d)};
}

/// The run of decimal digits at p, eight bytes at a time (SWAR): appends the
/// digits to `mantissa` (mantissa * 10^n + digits) and counts them in `digits`.
/// Reads whole 8-byte words only while p + 8 <= limit (the readable end, which
/// may lie past the text: the text ends at a non-digit); returns the end of the
/// run. Only the first 20 digits are accumulated exactly (then the caller gives up).
inline const char* digitRun(const char* p, const char* end, const char* limit, std::uint64_t& mantissa, int& digits) {
  while (limit - p >= 8) {
    const Digits8 run = digits8(p);
    if (run.count == 0) return p;
    mantissa = mantissa * kPow10Int[run.count] + run.value;
    digits += run.count;
    p += run.count;
    if (run.count < 8 || digits > 19) return p;
  }
  while (p < end && isDigit(*p) && digits <= 19) {
    mantissa = mantissa * 10 + static_cast<unsigned>(*p++ - '0');
    ++digits;
  }
  return p;
}

/// One float token at p (optional sign, decimal comma allowed: `comma` is set),
/// followed by whitespace or `end`; the correctly rounded float, possibly
/// infinite (the caller rejects it). nullptr when the token is not a number.
const char* parseFloat(const char* p, const char* end, const char* limit, float& v, bool& comma);

/// One integer (optional sign) followed by whitespace or the end. Up to 18
/// digits are accumulated directly (they cannot overflow); longer numbers go
/// through std::from_chars, which reports out-of-range values.
const char* parseInt(const char* p, const char* end, const char* limit, std::int64_t& v);

/// The outcome of scanning a range: `count` values written; `bad` the first
/// token that is not a valid number (nullptr: none), `nonfinite` when that
/// token is a NaN or infinite float; `comma` when a value used a decimal comma;
/// `stop` where the scan ended (end, `bad`, or the next token when out was full).
struct Scan {
  std::size_t count = 0;
  const char* bad = nullptr;
  bool nonfinite = false;
  bool comma = false;
  const char* stop = nullptr;
};

/// Up to `cap` floats of [p, end) into out.
Scan scanFloats(const char* p, const char* end, const char* limit, float* out, std::size_t cap);
/// Up to `cap` integers of [p, end) into out.
Scan scanInts(const char* p, const char* end, const char* limit, std::int64_t* out, std::size_t cap);

/// At most this many values can be in [p, end): each takes a character and a separator.
inline std::size_t maxValues(const char* p, const char* end) { return static_cast<std::size_t>(end - p) / 2 + 1; }

/// Texts shorter than this are parsed on the calling thread.
inline constexpr std::size_t kParallelBytes = std::size_t(1) << 18;

/// Splits [p, end) into `pieces` ranges at whitespace (a token is never cut):
/// writes pieces + 1 bounds, bounds[0] = p, bounds[pieces] = end; a piece may be empty.
void splitAtSpaces(const char* p, const char* end, std::size_t pieces, const char** bounds);

/// Every float of [p, end) into `out` (room for maxValues(p, end) values): on
/// `threads` threads (the caller's and threads - 1 more), one piece each, when
/// the text is at least `min_parallel` bytes. The same values and the same
/// first bad token as one scan: the earliest piece with a bad token reports it.
Scan parseFloatsParallel(const char* p, const char* end, const char* limit, float* out, unsigned threads,
                         std::size_t min_parallel = kParallelBytes);
/// Same for integers.
Scan parseIntsParallel(const char* p, const char* end, const char* limit, std::int64_t* out, unsigned threads,
                       std::size_t min_parallel = kParallelBytes);

}  // namespace ossa::collada::numbers
