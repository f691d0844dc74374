#include "dor/ui/OffscreenRenderer.hpp"

#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace dor::ui {

Rgb Image::at(int x, int y) const {
  const auto k =
      3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  return {rgb[k], rgb[k + 1], rgb[k + 2]};
}

int fontSizeFor(int width, int height) {
  return std::clamp(std::min(height / 36, width / 48), 11, 30);
}

namespace {

vtkSmartPointer<vtkRenderWindow> makeWindow(int width, int height) {
  if (width < 16 || height < 16 || width > 16384 || height > 16384)
    throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is out of range [16, 16384]");
  std::string why;
  if (!offscreenRenderingAvailable(&why)) throw std::runtime_error(why);
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  // A display without GLX (or a broken driver) would fail deep inside VTK; ask once.
  static const bool supported = window->SupportsOpenGL() != 0;
  if (!supported)
    throw std::runtime_error("the X display '" + std::string(std::getenv("DISPLAY")) +
                             "' offers no usable OpenGL (GLX); install libgl1-mesa-dri or run under "
                             "xvfb-run -a -s \"-screen 0 1920x1080x24\"");
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  window->SetWindowName("dor-gui offscreen");
  return window;
}

vtkSmartPointer<vtkRenderer> makeRenderer() {
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(colours::kBackground[0], colours::kBackground[1], colours::kBackground[2]);
  return renderer;
}

Image grab(vtkRenderWindow* window) {
  vtkNew<vtkWindowToImageFilter> filter;
  filter->SetInput(window);
  filter->SetInputBufferTypeToRGB();
  filter->ReadFrontBufferOff();
  filter->ShouldRerenderOff();
  filter->Update();
  vtkImageData* data = filter->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  Image image;
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize(3 * static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]));
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetScalars());
  if (!scalars || scalars->GetNumberOfComponents() != 3)
    throw std::runtime_error("could not read the rendered image");
  const std::size_t row = 3 * static_cast<std::size_t>(dims[0]);
  // VTK's rows run bottom to top.
  for (int y = 0; y < dims[1]; ++y)
    std::memcpy(image.rgb.data() + row * static_cast<std::size_t>(dims[1] - 1 - y),
                scalars->GetPointer(0) + row * static_cast<std::size_t>(y), row);
  return image;
}

void place(vtkRenderer* renderer, const CameraState& camera) {
  camera.apply(renderer->GetActiveCamera(), true);
  renderer->ResetCameraClippingRange();
}

}  // namespace

Image renderView(ViewKind kind, const SceneData& data, const ViewStyle& style, const CameraState& camera,
                 int width, int height) {
  auto window = makeWindow(width, height);
  auto renderer = makeRenderer();
  window->AddRenderer(renderer);
  ViewScene scene(renderer, kind);
  ViewStyle s = style;
  s.fontSize = fontSizeFor(width, height);
  s.widthPx = width;
  scene.update(data, s);
  place(renderer, camera);
  window->Render();
  return grab(window);
}

Image renderGrid(const SceneData& data, const std::array<ViewStyle, kViewCount>& styles,
                 const std::array<CameraState, kViewCount>& cameras, int width, int height) {
  auto window = makeWindow(width, height);
  // A full-window renderer first: its background is the gap between the views.
  auto frame = vtkSmartPointer<vtkRenderer>::New();
  frame->SetBackground(0.35, 0.35, 0.38);
  window->AddRenderer(frame);
  std::vector<vtkSmartPointer<vtkRenderer>> renderers;
  std::vector<std::unique_ptr<ViewScene>> scenes;
  const double gx = 1.0 / width, gy = 1.0 / height;  // one pixel each side
  for (int i = 0; i < kViewCount; ++i) {
    auto renderer = makeRenderer();
    const double x0 = (i % 2) * 0.5, y0 = i < 2 ? 0.5 : 0.0;
    renderer->SetViewport(x0 + gx, y0 + gy, x0 + 0.5 - gx, y0 + 0.5 - gy);
    window->AddRenderer(renderer);
    const auto index = static_cast<std::size_t>(i);
    auto scene = std::make_unique<ViewScene>(renderer, kGridOrder[index]);
    ViewStyle s = styles[index];
    s.fontSize = fontSizeFor(width / 2, height / 2);
    s.widthPx = width / 2;
    scene->update(data, s);
    place(renderer, cameras[index]);
    renderers.push_back(renderer);
    scenes.push_back(std::move(scene));
  }
  window->Render();
  return grab(window);
}

void writePng(const Image& image, const std::string& path) {
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<std::uint8_t*>(data->GetScalarPointer());
  const std::size_t row = 3 * static_cast<std::size_t>(image.width);
  for (int y = 0; y < image.height; ++y)
    std::memcpy(out + row * static_cast<std::size_t>(image.height - 1 - y),
                image.rgb.data() + row * static_cast<std::size_t>(y), row);
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path temporary = target.parent_path() / (".tmp-" + target.filename().string());
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(data);
  writer->SetFileName(temporary.string().c_str());
  writer->Write();
  std::error_code ec;
  if (writer->GetErrorCode() != 0 || !fs::exists(temporary)) {
    fs::remove(temporary, ec);
    throw std::runtime_error(path + ": cannot write PNG");
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error(path + ": cannot write PNG: " + ec.message());
  }
}

}  // namespace dor::ui
