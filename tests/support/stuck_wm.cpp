// ossa_test_stuck_wm COMMAND [ARGS...] — a window manager that never maps a
// window. It takes the root window's SubstructureRedirect (so every map request
// of a top-level window comes to it), never answers one, and runs COMMAND on the
// same display. It is how a window manager that is still starting up, or stuck,
// looks to a client: the test for the viewer's window-system deadline.
#include <X11/Xlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ossa_test_stuck_wm COMMAND [ARGS...]\n");
    return 2;
  }
  Display* d = XOpenDisplay(nullptr);
  if (!d) {
    std::fprintf(stderr, "ossa_test_stuck_wm: cannot open the display\n");
    return 2;
  }
  XSelectInput(d, DefaultRootWindow(d), SubstructureRedirectMask | SubstructureNotifyMask);
  XSync(d, False);  // the redirect is in place before COMMAND starts
  const pid_t child = fork();
  if (child < 0) return 2;
  if (child == 0) {
    execvp(argv[1], argv + 1);
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
  }
  XCloseDisplay(d);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
