// One frame to draw, as bytes: what the IDE's software 3D path (app/ide/scene_surface.h) sends
// to its helper process `acumen-cli-render serve`, which draws it with OSMesa and sends the
// pixels back. The IDE cannot draw with OSMesa itself: it links the system's GL, and both
// export the same GL entry points (render/CMakeLists.txt). No GL here.
//
// Wire format (little-endian, as the host; both ends are the same build): a request is a u32
// byte count and that many bytes of encodeRequest(); a reply is u32 width, u32 height, u32
// error length, the error text, then width*height*4 bytes RGBA (top row first; none when the
// error is not empty).
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "core/scene/bounds.h"
#include "core/scene/scene.h"

namespace acumen::render {

struct FrameRequest {
  int width = 0, height = 0;
  bool grid = false;
  // Post-multiplied onto the world before the frame's camera (the user's orbit, pan and zoom),
  // row-major as osg::Matrixd stores it; identity by default.
  std::array<double, 16> world{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  scene::Framing fit;
  scene::Scene scene;
};

void encodeRequest(const FrameRequest& r, std::string& out);
// False (with `error`) on a truncated or malformed request.
bool decodeRequest(std::string_view in, FrameRequest& r, std::string* error);

}  // namespace acumen::render
