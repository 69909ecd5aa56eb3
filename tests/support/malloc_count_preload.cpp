// An LD_PRELOAD library that counts a whole program's allocations at malloc, on every
// thread, inside a time window, and tells the program's own allocations from the
// libraries' by the caller's address (tests/alloc/viewer_alloc_test.cpp runs `ossa view`
// under it). Test code, not part of Ossa: it reads its settings from the environment.
//   OSSA_ALLOC_ARM_S     seconds after the first glfwPollEvents when counting starts
//   OSSA_ALLOC_DISARM_S  seconds after it when counting stops
//   OSSA_ALLOC_OUT       file written at exit: "engine N all M frames F", then a line
//                        "caller 0xOFFSET COUNT" per program call site that allocated
//                        (OFFSET from the load address: `addr2line -e ossa -f -C OFFSET`)
// "engine" counts allocations whose caller lies in the main executable's code, where the
// ossa program links the engine's static libraries, Dear ImGui included; the Vulkan loader,
// lavapipe, GLFW, libstdc++ and libc are shared libraries. "frames" counts the
// glfwPollEvents calls (one per viewer frame) inside the window.
#include <dlfcn.h>
#include <execinfo.h>
#include <fcntl.h>
#include <link.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace {

std::atomic<bool> g_armed{false};
std::atomic<std::uint64_t> g_all{0}, g_ours{0}, g_frames{0};
std::uintptr_t g_text_lo = 0, g_text_hi = 0;  // the main executable's executable segments
std::uintptr_t g_base = 0;                      // its load address (PIE): callers are reported from it

/// The program's own operator new, when it defines one (ossa does: app/large_block_new.cpp):
/// an allocation made there is attributed to operator new's caller, found by unwinding.
constexpr const char* kNewSymbols[] = {"_Znwm", "_Znam", "_ZnwmRKSt9nothrow_t", "_ZnamRKSt9nothrow_t",
                                       "_ZnwmSt11align_val_t", "_ZnamSt11align_val_t",
                                       "_ZnwmSt11align_val_tRKSt9nothrow_t", "_ZnamSt11align_val_tRKSt9nothrow_t"};
constexpr std::size_t kNews = sizeof kNewSymbols / sizeof kNewSymbols[0];
std::uintptr_t g_new_lo[kNews] = {}, g_new_hi[kNews] = {};
thread_local bool t_unwinding = false;

bool inProgram(std::uintptr_t c) { return c >= g_text_lo && c < g_text_hi; }

bool inProgramNew(std::uintptr_t c) {
  for (std::size_t i = 0; i < kNews; ++i)
    if (c >= g_new_lo[i] && c < g_new_hi[i]) return true;
  return false;
}

/// The address of the program's operator new functions (dladdr1 gives each symbol's size).
void findProgramNew() {
  for (std::size_t i = 0; i < kNews; ++i) {
    void* f = dlsym(RTLD_DEFAULT, kNewSymbols[i]);
    Dl_info info{};
    void* entry = nullptr;
    if (!f || !dladdr1(f, &info, &entry, RTLD_DL_SYMENT) || !entry) continue;
    const auto* sym = static_cast<const ElfW(Sym)*>(entry);
    const auto lo = reinterpret_cast<std::uintptr_t>(f);
    if (!inProgram(lo)) continue;  // libstdc++'s own
    g_new_lo[i] = lo;
    g_new_hi[i] = lo + sym->st_size;
  }
}

/// For an allocation made inside the program's operator new: the return address of whoever
/// called operator new (0 when the stack cannot be read).
std::uintptr_t callerOfNew() {
  if (t_unwinding) return 0;
  t_unwinding = true;
  void* frames[16];
  const int n = backtrace(frames, 16);
  t_unwinding = false;
  for (int i = 0; i + 1 < n; ++i)
    if (inProgramNew(reinterpret_cast<std::uintptr_t>(frames[i]))) return reinterpret_cast<std::uintptr_t>(frames[i + 1]);
  return 0;
}

/// The program's callers that allocated, with counts (open addressing; a full table drops the rest).
constexpr std::size_t kCallers = 512;
std::atomic<std::uintptr_t> g_caller[kCallers];
std::atomic<std::uint64_t> g_caller_count[kCallers];

void noteCaller(std::uintptr_t c) {
  for (std::size_t i = (c >> 4) % kCallers, n = 0; n < kCallers; i = (i + 1) % kCallers, ++n) {
    std::uintptr_t seen = g_caller[i].load(std::memory_order_relaxed);
    if (seen == 0 && g_caller[i].compare_exchange_strong(seen, c)) seen = c;
    if (seen != c) continue;
    g_caller_count[i].fetch_add(1, std::memory_order_relaxed);
    return;
  }
}
double g_arm_s = 1e30, g_disarm_s = 1e30, g_t0 = -1.0;

double seconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

/// The first object dl_iterate_phdr reports is the main program: its executable PT_LOADs.
int findMainText(dl_phdr_info* info, std::size_t, void*) {
  g_base = info->dlpi_addr;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD || !(ph.p_flags & PF_X)) continue;
    const std::uintptr_t lo = info->dlpi_addr + ph.p_vaddr, hi = lo + ph.p_memsz;
    if (g_text_lo == 0 || lo < g_text_lo) g_text_lo = lo;
    if (hi > g_text_hi) g_text_hi = hi;
  }
  return 1;  // stop after the main program
}

double envSeconds(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::strtod(v, nullptr) : 1e30;
}

[[gnu::constructor]] void start() {
  dl_iterate_phdr(findMainText, nullptr);
  findProgramNew();
  void* warm[4];
  backtrace(warm, 4);  // loads the unwinder now, not inside a counted malloc
  g_arm_s = envSeconds("OSSA_ALLOC_ARM_S");
  g_disarm_s = envSeconds("OSSA_ALLOC_DISARM_S");
}

[[gnu::destructor]] void report() {
  g_armed = false;
  const char* path = std::getenv("OSSA_ALLOC_OUT");
  if (!path || g_t0 < 0.0) return;  // only the process that ran the viewer's loop
  char line[160];
  const int n = std::snprintf(line, sizeof line, "engine %llu all %llu frames %llu\n",
                              static_cast<unsigned long long>(g_ours.load()),
                              static_cast<unsigned long long>(g_all.load()),
                              static_cast<unsigned long long>(g_frames.load()));
  const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  bool ok = n > 0 && write(fd, line, static_cast<std::size_t>(n)) == n;
  for (std::size_t i = 0; ok && i < kCallers; ++i) {
    const std::uintptr_t c = g_caller[i].load();
    if (c == 0) continue;
    const int m = std::snprintf(line, sizeof line, "caller 0x%llx %llu\n", static_cast<unsigned long long>(c - g_base),
                                static_cast<unsigned long long>(g_caller_count[i].load()));
    ok = m > 0 && write(fd, line, static_cast<std::size_t>(m)) == m;
  }
  close(fd);
}

}  // namespace

/// Counts one allocation while armed (support/malloc_interpose.hpp calls it).
void allocNote(const void* caller);
void allocNote(const void* caller) {
  if (!g_armed.load(std::memory_order_relaxed)) return;
  g_all.fetch_add(1, std::memory_order_relaxed);
  auto c = reinterpret_cast<std::uintptr_t>(caller);
  if (inProgramNew(c)) c = callerOfNew();
  if (!inProgram(c)) return;
  g_ours.fetch_add(1, std::memory_order_relaxed);
  noteCaller(c);
}

extern "C" {

/// The viewer calls glfwPollEvents once per frame: the clock of the counting window.
void glfwPollEvents() {
  using Fn = void (*)();
  static Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "glfwPollEvents"));
  const double now = seconds();
  if (g_t0 < 0.0) g_t0 = now;
  const double t = now - g_t0;
  const bool armed = t >= g_arm_s && t < g_disarm_s;
  g_armed.store(armed);
  if (armed) g_frames.fetch_add(1, std::memory_order_relaxed);
  if (real) real();
}

}

#include "support/malloc_interpose.hpp"
