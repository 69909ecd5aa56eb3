#pragma once
// The heap-allocation counter of test_anim (operator new is replaced in
// systems_test.cpp): allocations are counted while g_counting is set.
#include <atomic>

namespace ossa::test {
extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;
}  // namespace ossa::test
