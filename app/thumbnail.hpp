#pragma once
// ossa render MODEL --thumbnail OUT.png: one framed frame for a service that
// thumbnails uploads (docs/cli.md, "Thumbnails").
#include <string>

#include "app.hpp"
#include "ossa/render/camera.hpp"

namespace ossa::app {

/// Renders args.model's first clip (or --clip) at mid-clip (or --time), framed
/// by framedOrbit, writes args.thumbnail atomically and prints one JSON line.
int runThumbnail(const RenderArgs& args);

/// An orbit at (yaw, pitch) whose view of `bounds`' eight corners fills `fill`
/// of the image in its tighter axis, centred (a perspective view of the box,
/// not of its bounding sphere, so a tall character fills a square image).
Orbit framedOrbit(const Aabb& bounds, float aspect, float fill = 0.9f, float fov_y = 0.8f, float yaw = 0.6f,
                  float pitch = 0.25f);

/// The one error line of a render past --timeout.
std::string renderTimeoutMessage(const RenderArgs& args);

}  // namespace ossa::app
