#include "window_deadline.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>

namespace ossa::app {

void callWithDeadline(std::string_view what, double limit_s, const std::function<void()>& call) {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  const std::string name(what);
  std::thread watchdog([&] {
    std::unique_lock lock(m);
    if (cv.wait_for(lock, std::chrono::duration<double>(limit_s), [&] { return done; })) return;
    std::fflush(stdout);
    std::fprintf(stderr,
                 "ossa: error: the window system did not answer within %g s: %s (is a window manager running "
                 "and mapping windows?)\n",
                 limit_s, name.c_str());
    std::fflush(stderr);
    std::_Exit(1);
  });
  call();
  {
    std::lock_guard lock(m);
    done = true;
  }
  cv.notify_one();
  watchdog.join();
}

}  // namespace ossa::app
