#include "Headless.hpp"

#include <array>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "dor/core/Inputs.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/Report.hpp"
#include "dor/ui/Camera.hpp"
#include "dor/ui/DemoScene.hpp"
#include "dor/ui/OffscreenRenderer.hpp"
#include "dor/ui/PrivateDisplay.hpp"

namespace {

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::pair<int, int> parseSize(const std::string& text) {
  const auto x = text.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    std::size_t endW = 0, endH = 0;
    const int w = std::stoi(text.substr(0, x), &endW);
    const int h = std::stoi(text.substr(x + 1), &endH);
    if (endW != x || endH != text.size() - x - 1 || w < 16 || h < 16 || w > 16384 || h > 16384)
      throw std::invalid_argument("");
    return {w, h};
  } catch (const std::logic_error&) {
    throw BadInput("--size: expected WxH with sides in [16, 16384], got '" + text + "'");
  }
}

dor::ui::CameraPreset parseCamera(const std::string& name) {
  if (name == "home") return dor::ui::CameraPreset::Home;
  if (name == "top") return dor::ui::CameraPreset::Top;
  if (name == "side") return dor::ui::CameraPreset::Side;
  if (name == "front") return dor::ui::CameraPreset::Front;
  throw BadInput("--camera: expected home, top, side or front, got '" + name + "'");
}

}  // namespace

int runHeadless(const HeadlessOptions& options) {
  using namespace dor::ui;
  dor::FramePair pair;
  dor::PipelineParams params;
  std::pair<int, int> size;
  CameraPreset preset;
  // Everything the user gave is checked before any work: a bad input exits with 2.
  try {
    if (options.out.empty()) throw BadInput("--headless needs --out DIR");
    size = parseSize(options.size);
    preset = parseCamera(options.camera);
    params = options.inputs->params();
    pair = options.hasInputs ? dor::loadFramePair(options.inputs->resolve(), params.align) : makeDemoPair();
  } catch (const std::exception& e) {
    std::cerr << "dor-gui: error: " << e.what() << "\n";
    return 2;
  }
  try {
    const auto result = dor::runPipeline(pair, params);
    dor::writeRunOutputs(options.out, pair, result, params);
    for (const auto& w : result.warnings) std::cerr << "dor-gui: warning: " << w << "\n";

    const auto display = PrivateDisplay::startIfNeeded();
    if (display) std::cerr << "dor-gui: no DISPLAY; started a private Xvfb on " << display->display() << "\n";
    std::string why;
    if (!offscreenRenderingAvailable(&why)) throw std::runtime_error(why);

    const auto start = std::chrono::steady_clock::now();
    const auto& o = pair.a.sensor_origin;
    const CameraState camera = presetCamera(preset, {o.x(), o.y(), o.z()});
    const SceneData data{&pair, &result};
    const AutoRanges ranges = autoRanges(pair);
    ViewStyle style;
    style.heightRange = ranges.height;
    style.intensityRange = ranges.intensity;
    style.pointSize = 2;
    const auto [w, h] = size;
    namespace fs = std::filesystem;
    std::array<ViewStyle, kViewCount> styles;
    std::array<CameraState, kViewCount> cameras;
    for (std::size_t k = 0; k < kGridOrder.size(); ++k) {
      const ViewKind kind = kGridOrder[k];
      writePng(renderView(kind, data, style, camera, w, h),
               (fs::path(options.out) / (std::string(viewFileName(kind)) + ".png")).string());
      styles[k] = style;
      cameras[k] = camera;
    }
    writePng(renderGrid(data, styles, cameras, w, h), (fs::path(options.out) / "grid.png").string());
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    int dynamicClusters = 0;
    for (const auto& c : result.clusters) dynamicClusters += c.dynamic && c.frame == 0;
    std::cout << std::fixed << std::setprecision(1) << "A: " << pair.a.size() << " points, "
              << result.count(result.a, dor::PointLabel::Dynamic) << " removed in " << dynamicClusters
              << (dynamicClusters == 1 ? " cluster" : " clusters")
              << "; rendered a.png b.png clusters.png removed.png grid.png (" << w << "x" << h << ") in "
              << ms << " ms; wrote " << options.out << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dor-gui: error: " << e.what() << "\n";
    return 1;
  }
}
