#include "deadline_backstop.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace ossa::app {

DeadlineBackstop::DeadlineBackstop(double limit_s, std::string message) : message_(std::move(message)) {
  if (limit_s > 0.0) thread_ = std::thread([this, limit_s] { watch(limit_s); });
}

DeadlineBackstop::~DeadlineBackstop() {
  {
    std::lock_guard lock(m_);
    done_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void DeadlineBackstop::writing(const std::filesystem::path& path) {
  std::lock_guard lock(m_);
  writing_ = path;
}

void DeadlineBackstop::watch(double limit_s) {
  std::unique_lock lock(m_);
  if (cv_.wait_for(lock, std::chrono::duration<double>(limit_s + kGraceSeconds), [&] { return done_; })) return;
  // The lock stays held: writing() cannot change the path while it is cleaned up.
  if (!writing_.empty()) removeTemporaries(writing_);
  std::fflush(stdout);
  std::fprintf(stderr, "ossa: error: %s\n", message_.c_str());
  std::fflush(stderr);
  std::_Exit(1);
}

void removeTemporaries(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const std::string prefix = path.filename().string() + ".tmp-" + std::to_string(static_cast<long>(getpid())) + "-";
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().starts_with(prefix)) fs::remove(it->path(), ec);
}

}  // namespace ossa::app
