// Live-tuning latency of dor-gui: the time from a parameter change (decision threshold, octree
// resolution) to the four viewports updated: pipeline re-run on the worker + scene rebuild +
// render. Median of several changes, on the real KITTI pair (when present) and the demo scene.
// Needs an X display; without one it starts a private Xvfb. The goal is under 100 ms.
// Options: --runs N (changes per parameter), --window WxH (window size, default 1600x1000).
#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QSize>
#include <QSurfaceFormat>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "dor/core/Inputs.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/ui/DemoScene.hpp"
#include "dor/ui/LiveRunner.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/ParamPanel.hpp"
#include "dor/ui/PrivateDisplay.hpp"
#include "dor/ui/Viewport.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

bool waitFor(dor::ui::MainWindow& w, int& shown, int target, int timeoutMs) {
  QElapsedTimer t;
  t.start();
  while (shown < target || w.busy()) {
    if (t.elapsed() > timeoutMs) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents | QEventLoop::WaitForMoreEvents, 5);
  }
  // The views have rendered; let Qt composite them into the window too.
  QCoreApplication::processEvents();
  return true;
}

void settle(int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
}

struct Figures {
  std::vector<double> total, pipeline, scene, render;
};

void bench(const std::string& name, std::shared_ptr<const dor::FramePair> pair, int runs, QSize size) {
  dor::ui::MainWindow window;
  window.setErrorDialogsEnabled(false);
  window.resize(size);
  window.show();
  window.runner()->setDebounceMs(0);  // the debounce is a UI choice, not latency
  int shown = 0;
  QObject::connect(&window, &dor::ui::MainWindow::resultShown, [&] { ++shown; });
  QElapsedTimer first;
  first.start();
  window.setPair(pair, QString::fromStdString(name));
  if (!waitFor(window, shown, 1, 600000)) {
    std::cout << name << ": the first run did not finish\n";
    return;
  }
  std::printf("%s: A %zu points, B %zu points; first full run + views %.0f ms\n", name.c_str(),
              pair->a.size(), pair->b.size(), static_cast<double>(first.elapsed()));

  {
    std::vector<double> idle;
    for (int i = 0; i < 5; ++i) {
      QElapsedTimer t;
      t.start();
      window.viewport(dor::ui::ViewKind::Removed)->render();
      idle.push_back(static_cast<double>(t.nsecsElapsed()) / 1e6);
    }
    std::printf("  redraw of one unchanged view: %.1f ms (the renderer's floor)\n", median(idle));
  }
  struct Change {
    const char* key;
    double a, b;
  };
  for (const Change& change : {Change{"decision.evidence.vacated_share", 0.15, 0.9},
                               Change{"change.visibility.match_tolerance", 0.25, 0.3},
                               Change{"ground.distance_threshold", 0.25, 0.2}}) {
    Figures f;
    for (int i = 0; i < runs; ++i) {
      const double value = i % 2 == 0 ? change.a : change.b;
      settle(300);  // each change starts from an idle window
      QElapsedTimer t;
      t.start();
      const int target = shown + 1;
      window.paramPanel()->setValue(change.key, value);
      if (!waitFor(window, shown, target, 120000)) {
        std::cout << "  " << change.key << ": no result\n";
        break;
      }
      const double total = static_cast<double>(t.nsecsElapsed()) / 1e6;
      double pipeline = 0;
      for (const auto& s : window.result()->stages)
        if (std::find(window.lastRecomputed().begin(), window.lastRecomputed().end(), s.name) !=
            window.lastRecomputed().end())
          pipeline += s.ms;
      f.total.push_back(total);
      f.pipeline.push_back(pipeline);
      f.scene.push_back(window.lastSceneMs());
      f.render.push_back(window.lastRenderMs());
    }
    std::string redone;
    for (const auto& s : window.lastRecomputed()) redone += (redone.empty() ? "" : ",") + s;
    std::printf(
        "  %-26s change -> updated views: median %6.1f ms (pipeline %.1f [%s], scene %.1f, render %.1f; "
        "min %.1f, max %.1f; %zu runs) %s\n",
        change.key, median(f.total), median(f.pipeline), redone.c_str(), median(f.scene), median(f.render),
        f.total.empty() ? 0 : *std::min_element(f.total.begin(), f.total.end()),
        f.total.empty() ? 0 : *std::max_element(f.total.begin(), f.total.end()), f.total.size(),
        median(f.total) < 100 ? "(< 100 ms goal)" : "(over the 100 ms goal)");
  }
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 9;
  QSize size(1600, 1000);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    int w = 0, h = 0;
    if (arg == "--window" && i + 1 < argc && std::sscanf(argv[++i], "%dx%d", &w, &h) == 2) size = QSize(w, h);
  }
  std::unique_ptr<dor::ui::PrivateDisplay> display;
  try {
    display = dor::ui::PrivateDisplay::startIfNeeded();
    if (display)
      std::cerr << "dor_gui_bench: no DISPLAY; started a private Xvfb on " << display->display() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "dor_gui_bench: " << e.what() << "\n";
    return 1;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("DOR-bench");
  QApplication::setApplicationName("dor_gui_bench");

  const std::string kitti = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";
  if (std::filesystem::exists(kitti + "/velodyne/000001.bin")) {
    dor::InputSpec spec;
    spec.kitti = kitti;
    spec.index_a = 0;
    spec.index_b = 1;
    bench("KITTI 00 pair 0 1", std::make_shared<dor::FramePair>(dor::loadFramePair(spec)), runs, size);
  } else {
    std::cout << "KITTI 00 pair 0 1: skipped, " << kitti << " is not there\n";
  }
  if (dor::ui::demoAvailable())
    bench("demo scene", std::make_shared<dor::FramePair>(dor::ui::makeDemoPair()), runs, size);
  else
    std::cout << "demo scene: skipped, built without dor_sim\n";
  return 0;
}
