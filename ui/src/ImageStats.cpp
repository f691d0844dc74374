#include "dor/ui/ImageStats.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace dor::ui {

bool isRemovedRed(const Rgb& c) {
  return c[0] >= 200 && c[1] <= 60 && c[2] <= 60;
}

PixelCounts countPixels(const Image& image) {
  PixelCounts counts;
  const Rgb bg = {static_cast<std::uint8_t>(std::lround(colours::kBackground[0] * 255)),
                  static_cast<std::uint8_t>(std::lround(colours::kBackground[1] * 255)),
                  static_cast<std::uint8_t>(std::lround(colours::kBackground[2] * 255))};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgb c = image.at(x, y);
      ++counts.total;
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(c[k]) - int(bg[k])));
      if (d > 6) ++counts.nonBackground;
      if (isRemovedRed(c)) ++counts.red;
      if (c[0] >= 220 && c[1] >= 220 && c[2] <= 60) ++counts.highlight;
    }
  return counts;
}

Image readPng(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": no such file");
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a PNG file");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  const int components = data->GetNumberOfScalarComponents();
  if (data->GetScalarType() != VTK_UNSIGNED_CHAR || components < 3)
    throw std::runtime_error(path + ": expected an 8-bit RGB PNG");
  Image image;
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize(3 * static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]));
  const auto* in = static_cast<const std::uint8_t*>(data->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) {
      const std::size_t src =
          static_cast<std::size_t>(components) *
          (static_cast<std::size_t>(dims[1] - 1 - y) * static_cast<std::size_t>(dims[0]) + x);
      const std::size_t dst = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(dims[0]) + x);
      std::memcpy(image.rgb.data() + dst, in + src, 3);
    }
  return image;
}

}  // namespace dor::ui
