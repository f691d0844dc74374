#include <QVTKOpenGLNativeWidget.h>
#include <pcl/console/print.h>
#include <QApplication>
#include <QStringList>
#include <QSurfaceFormat>
#include <QUndoStack>
#include <cstdlib>
#include <iostream>

#include "Headless.hpp"
#include "InputOptions.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/SettingsKeys.hpp"

int main(int argc, char** argv) {
  // PCL's console messages (RANSAC's "sample points too similar") are not the user's business.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  CLI::App app{
      "dor-gui: inspect dynamic-object removal on a pair of LiDAR frames. Without input options it opens the "
      "built-in demo scene.",
      "dor-gui"};
  InputOptions inputs;
  inputs.addTo(app);
  HeadlessOptions headless;
  headless.inputs = &inputs;
  bool headlessMode = false;
  app.add_flag("--headless", headlessMode,
               "no window: render the four views and the grid to PNG and write what `dor run` writes");
  app.add_option("--out", headless.out, "output folder (--headless)");
  app.add_option("--size", headless.size, "image size WxH (--headless)")->capture_default_str();
  app.add_option("--camera", headless.camera, "home, top, side or front (--headless)")->capture_default_str();
  std::string labelsA, labelsB;
  app.add_option("--labels-a", labelsA,
                 "ground truth of frame A (SemanticKITTI .label): colour by truth, live score");
  app.add_option("--labels-b", labelsB, "ground truth of frame B (SemanticKITTI .label)");
  std::vector<std::string> files;
  app.add_option(
      "files", files,
      "files to open as if dropped on the window: two clouds, a sequence folder, a parameter or hand "
      "decision file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  headless.hasInputs = !inputs.spec.a.empty() || !inputs.spec.b.empty() || !inputs.spec.kitti.empty() ||
                       inputs.bag.given() || !inputs.pair.empty() || !inputs.spec.pose_b_to_a.empty() ||
                       !inputs.sensorOrigin.empty();
  if (headlessMode) return runHeadless(headless);
  if (!headless.out.empty()) {
    std::cerr << "dor-gui: error: --out is for --headless\n";
    return 2;
  }
  if (headless.hasInputs && !files.empty()) {
    std::cerr << "dor-gui: error: give input options or files to open, not both\n";
    return 2;
  }

  dor::InputSpec spec;
  dor::PipelineParams params;
  try {
    params = inputs.params();
    if (headless.hasInputs) spec = inputs.resolve();
  } catch (const std::exception& e) {
    std::cerr << "dor-gui: error: " << e.what() << "\n";
    return 2;
  }
  const char* display = std::getenv("DISPLAY");
  const char* platform = std::getenv("QT_QPA_PLATFORM");
  if ((!display || !*display) && (!platform || !*platform)) {
    std::cerr << "dor-gui: error: no X display (DISPLAY is not set). The window needs one: run under "
                 "xvfb-run -a -s \"-screen 0 1920x1080x24\", or use --headless --out DIR for images.\n";
    return 1;
  }

  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication application(argc, argv);
  QApplication::setOrganizationName(dor::ui::settings::kOrganisation);
  QApplication::setApplicationName(dor::ui::settings::kApplication);
  dor::ui::MainWindow window;
  window.show();
  window.setParams(params);
  window.undoStack()->clear();  // the starting parameters are no step to undo
  if (headless.hasInputs) {
    window.openInputs(spec, QString::fromStdString(labelsA), QString::fromStdString(labelsB));
  } else if (!files.empty()) {
    QStringList paths;
    for (const auto& f : files) paths << QString::fromStdString(f);
    window.handleFiles(paths);
  } else {
    window.openDemo();
  }
  return application.exec();
}
