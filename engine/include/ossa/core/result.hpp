#pragma once
// Result<T> and Error: how every fallible operation in Ossa reports failure.
// Library code never throws across the public API and never calls exit()/abort()
// on bad input; it returns an Error describing what went wrong and where.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <variant>

#include "ossa/core/assert.hpp"

namespace ossa {

/// What kind of failure an Error is. Stable; tests and callers switch on it.
enum class Errc : std::uint8_t {
  io,                ///< file missing, unreadable, a directory, write failed
  parse,             ///< malformed syntax (XML, numbers)
  invalid_data,      ///< well-formed but inconsistent (counts, indices, NaN, refs)
  unsupported,       ///< a valid feature Ossa does not implement
  not_found,         ///< a named thing (clip, joint, plugin, device) does not exist
  invalid_argument,  ///< a caller passed a bad value (flags, options)
  vulkan,            ///< a Vulkan call failed; Error::vk_result holds the VkResult
  out_of_memory,     ///< host or device allocation failed
  device_lost,       ///< VK_ERROR_DEVICE_LOST
  limit,             ///< over a limit the caller set (ImportLimits, a deadline)
};

/// A failure: a code, a human-readable message and where it happened.
struct Error {
  Errc code = Errc::invalid_data;
  std::string message;   ///< plain-language description, no trailing newline
  std::string file;      ///< the input file, empty when none applies
  int line = 0;          ///< 1-based line in `file`, 0 when unknown
  std::string element;   ///< element path inside the file, e.g. "library_geometries/geometry[@id='x']/mesh"
  int vk_result = 0;     ///< the VkResult for Errc::vulkan / device_lost, else 0

  /// "FILE:LINE: ELEMENT: message" with absent parts left out.
  std::string str() const;
};

/// Builds an Error without the file context (the caller adds it).
inline Error makeError(Errc code, std::string message) {
  Error e;
  e.code = code;
  e.message = std::move(message);
  return e;
}

/// Either a T or an Error. Access to the wrong alternative is a contract
/// violation (OSSA_ASSERT), not undefined behaviour.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}            // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}        // NOLINT: implicit by design

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { OSSA_ASSERT(ok(), "Result::value() on an error"); return std::get<0>(v_); }
  const T& value() const& { OSSA_ASSERT(ok(), "Result::value() on an error"); return std::get<0>(v_); }
  T&& value() && { OSSA_ASSERT(ok(), "Result::value() on an error"); return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { OSSA_ASSERT(!ok(), "Result::error() on a value"); return std::get<1>(v_); }
  Error& error() { OSSA_ASSERT(!ok(), "Result::error() on a value"); return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

/// Result of an operation that yields nothing but may fail. The Error lives on
/// the heap, so a successful Status is one pointer (returned in a register:
/// cheap in hot loops that check a Status per element).
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::make_unique<Error>(std::move(error))) {}  // NOLINT
  Result(const Result& other) : error_(other.error_ ? std::make_unique<Error>(*other.error_) : nullptr) {}
  Result(Result&&) noexcept = default;
  Result& operator=(const Result& other) {
    if (this != &other) error_ = other.error_ ? std::make_unique<Error>(*other.error_) : nullptr;
    return *this;
  }
  Result& operator=(Result&&) noexcept = default;
  ~Result() = default;

  bool ok() const { return !error_; }
  explicit operator bool() const { return ok(); }
  const Error& error() const { OSSA_ASSERT(error_, "Result::error() on success"); return *error_; }
  Error& error() { OSSA_ASSERT(error_, "Result::error() on success"); return *error_; }

 private:
  std::unique_ptr<Error> error_;
};

using Status = Result<void>;

}  // namespace ossa

/// Propagates an error from an expression yielding Result<...>.
#define OSSA_TRY(expr)                                  \
  do {                                                  \
    auto&& ossa_try_r_ = (expr);                        \
    if (!ossa_try_r_.ok()) return ossa_try_r_.error();  \
  } while (0)
