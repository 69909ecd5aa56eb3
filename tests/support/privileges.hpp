#pragma once
// Permission tests that also mean something when the suite runs as root (as CI
// does). Root reads and writes any file through three capabilities:
// CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH and CAP_FOWNER. Without them a mode-000
// file is as unreadable to root as to anyone, so the test exercises the real
// EACCES path instead of skipping.
#include <linux/capability.h>
#include <linux/securebits.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstring>
#include <string>

namespace ossa::test {

namespace detail {
inline constexpr unsigned kFileOverrideCaps[] = {CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER};

inline bool capGet(__user_cap_data_struct (&data)[2]) {
  __user_cap_header_struct hdr{_LINUX_CAPABILITY_VERSION_3, 0};
  return syscall(SYS_capget, &hdr, data) == 0;
}
inline bool capSet(__user_cap_data_struct (&data)[2]) {
  __user_cap_header_struct hdr{_LINUX_CAPABILITY_VERSION_3, 0};
  return syscall(SYS_capset, &hdr, data) == 0;
}
}  // namespace detail

/// For its lifetime, the calling thread cannot bypass file permissions: the
/// file-override capabilities leave its effective set (they stay permitted,
/// and come back when the guard ends). Without privileges it changes nothing.
/// `ok()` is false (with `error()`) only when the kernel refused the change.
class WithoutFileOverride {
public:
  WithoutFileOverride() {
    if (!detail::capGet(saved_)) {
      error_ = std::string("capget: ") + std::strerror(errno);
      return;
    }
    __user_cap_data_struct reduced[2];
    std::memcpy(reduced, saved_, sizeof reduced);
    for (unsigned cap : detail::kFileOverrideCaps) reduced[cap / 32].effective &= ~(1u << (cap % 32));
    if (!detail::capSet(reduced)) {
      error_ = std::string("capset: ") + std::strerror(errno);
      return;
    }
    active_ = true;
  }
  ~WithoutFileOverride() {
    if (active_) detail::capSet(saved_);
  }
  WithoutFileOverride(const WithoutFileOverride&) = delete;
  WithoutFileOverride& operator=(const WithoutFileOverride&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

private:
  __user_cap_data_struct saved_[2]{};
  bool active_ = false;
  std::string error_;
};

/// Call in a forked child just before exec: the program it runs starts with no
/// capabilities even as root (SECBIT_NOROOT: uid 0 gets no capabilities at
/// exec), so it meets file permissions like any user. Returns false if the
/// kernel refused; a non-root child has no capabilities anyway.
inline bool execWithoutRootPrivileges() {
  if (geteuid() != 0) return true;
  return prctl(PR_SET_SECUREBITS, SECBIT_NOROOT, 0, 0, 0) == 0;
}

}  // namespace ossa::test
