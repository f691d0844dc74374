#pragma once

#include <QImage>
#include <cstring>

#include "dor/ui/OffscreenRenderer.hpp"

namespace dor::ui::test {

// A grabbed widget image as the renderer's Image, for dor::ui::countPixels.
inline Image toImage(const QImage& q) {
  const QImage rgb = q.convertToFormat(QImage::Format_RGB888);
  Image image;
  image.width = rgb.width();
  image.height = rgb.height();
  image.rgb.resize(3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    std::memcpy(image.rgb.data() + 3 * static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width),
                rgb.constScanLine(y), 3 * static_cast<std::size_t>(image.width));
  return image;
}

// Pixels of exactly this colour.
inline long long pixelsOf(const Image& image, const Rgb& colour) {
  long long n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += image.at(x, y) == colour;
  return n;
}

}  // namespace dor::ui::test
