// ossa view: placeholder until the viewer lands.
#include "app.hpp"
namespace ossa::app {
int runView(const ViewArgs&) { return fail("view: not built yet"); }
}  // namespace ossa::app
