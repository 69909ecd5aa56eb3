#pragma once
// The backstop behind a command's cooperative deadline (--timeout).
//
// The render loop checks its Deadline between frames and the importer checks
// its own at safe points, so a command normally stops by itself with a clean
// error. A single call can still run long past it (one huge frame on a CPU
// device, a stuck driver) and cannot be interrupted, so the program also runs
// this watchdog: a grace period after the limit, it removes the temporary file
// of the output being written (if any), prints one error line and ends the
// process with status 1 (std::_Exit). Library code never exits; this is the app.
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

namespace ossa::app {

class DeadlineBackstop {
 public:
  /// Seconds after the limit before the backstop fires.
  static constexpr double kGraceSeconds = 2.0;
  /// Starts the watchdog; `limit_s` <= 0 starts nothing. `message` is the error line's text.
  DeadlineBackstop(double limit_s, std::string message);
  /// Stops the watchdog (the command finished in time).
  ~DeadlineBackstop();
  DeadlineBackstop(const DeadlineBackstop&) = delete;
  DeadlineBackstop& operator=(const DeadlineBackstop&) = delete;
  /// The file being written now: on firing, its temporary files of this process
  /// ("<path>.tmp-<pid>-*", see writePng) are removed. Empty: none.
  void writing(const std::filesystem::path& path);

 private:
  void watch(double limit_s);
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::string message_;
  std::filesystem::path writing_;
  std::thread thread_;
};

/// Removes "<path>.tmp-<pid>-*" beside `path` (the temporaries of this process).
void removeTemporaries(const std::filesystem::path& path);

}  // namespace ossa::app
