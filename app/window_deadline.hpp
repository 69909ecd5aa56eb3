#pragma once
// A deadline for the window-system calls that can block forever.
//
// GLFW 3.3 (Debian 12) maps a new window and then waits for its VisibilityNotify
// in a loop that only times out while Xlib's event queue is empty. When a window
// manager takes the map request and never maps the window (one that is still
// starting up, or a stuck one), the queue holds the window's own PropertyNotify
// events and glfwCreateWindow spins forever (docs/reliability.md, "Window tests
// under load"). A call stuck inside GLFW cannot be cancelled, so the viewer runs
// such calls under a deadline: past it, one error line and exit status 1.
#include <functional>
#include <string_view>

namespace ossa::app {

/// How long the window system may take to create, show, minimize or restore a
/// window. A loaded machine takes well under a second.
inline constexpr double kWindowSystemDeadlineSeconds = 20.0;

/// Runs `call` on this thread. If it has not returned within `limit_s` seconds,
/// prints "ossa: error: the window system did not answer within N s: WHAT ..."
/// and ends the process with status 1 (std::_Exit: the stuck thread cannot be
/// unwound). Nothing else runs during the call, so no output file is half-written.
void callWithDeadline(std::string_view what, double limit_s, const std::function<void()>& call);

}  // namespace ossa::app
