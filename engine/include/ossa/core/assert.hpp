#pragma once
// Contract checks that stay on in every build type. A failed OSSA_ASSERT is a
// programming error inside Ossa or its caller (never bad input, which gets an
// Error): it prints the condition and location and aborts. Death tests cover them.
#include <source_location>

namespace ossa::detail {
[[noreturn]] void assertFailed(const char* condition, const char* message, std::source_location where);
}

#define OSSA_ASSERT(cond, msg)                                                       \
  do {                                                                               \
    if (!(cond)) [[unlikely]]                                                        \
      ::ossa::detail::assertFailed(#cond, msg, std::source_location::current());     \
  } while (0)
