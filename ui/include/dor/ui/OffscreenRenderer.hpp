#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dor/ui/Camera.hpp"
#include "dor/ui/ViewScene.hpp"

// Offscreen rendering of the views through the same ViewScene code as the window: the headless
// mode's PNGs and the window's screenshot exports at a chosen resolution. Needs an X display
// (Debian's VTK is GLX-only); see PrivateDisplay.hpp.
namespace dor::ui {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // rows top to bottom

  Rgb at(int x, int y) const;
};

// The grid's layout: A top left, B top right, clusters bottom left, removed bottom right.
constexpr std::array<ViewKind, kViewCount> kGridOrder = {ViewKind::A, ViewKind::B, ViewKind::Clusters,
                                                         ViewKind::Removed};

// Legend and title size (px) for a view of that many pixels: narrow views get smaller text.
int fontSizeFor(int width, int height);

Image renderView(ViewKind kind, const SceneData& data, const ViewStyle& style, const CameraState& camera,
                 int width, int height);
Image renderGrid(const SceneData& data, const std::array<ViewStyle, kViewCount>& styles,
                 const std::array<CameraState, kViewCount>& cameras, int width, int height);
// Through a temporary file; throws std::runtime_error naming the path on failure.
void writePng(const Image& image, const std::string& path);

// True when an OpenGL render window can be made (an X display is reachable and has GLX).
bool offscreenRenderingAvailable(std::string* why = nullptr);

}  // namespace dor::ui
