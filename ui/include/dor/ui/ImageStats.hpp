#pragma once

#include <string>

#include "dor/ui/OffscreenRenderer.hpp"

// Structural checks of rendered images (tests, bench): software and hardware renderers differ
// in detail, so images are compared by content, not bytes.
namespace dor::ui {

struct PixelCounts {
  long long total = 0;
  long long nonBackground = 0;  // differs from the view background by more than a few levels
  long long red = 0;            // saturated red: the removed objects
  long long highlight = 0;      // the selected cluster's yellow
};

PixelCounts countPixels(const Image& image);
bool isRemovedRed(const Rgb& c);
// Throws std::runtime_error naming the file when it is not a readable PNG.
Image readPng(const std::string& path);

}  // namespace dor::ui
