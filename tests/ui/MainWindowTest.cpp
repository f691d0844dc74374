// The main window on the demo pair, driven through its widgets and public API.
#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <QApplication>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QMessageBox>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <fstream>
#include <nlohmann/json.hpp>

#include "TestImages.hpp"
#include "TestPairs.hpp"
#include "TestUtil.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/HelpOverlay.hpp"
#include "dor/ui/ImageStats.hpp"
#include "dor/ui/LiveRunner.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/ParamPanel.hpp"
#include "dor/ui/ParamTable.hpp"
#include "dor/ui/Viewport.hpp"

using namespace dor::ui;
using dor::ui::test::toImage;

namespace {

// With DOR_UI_TEST_SNAPSHOTS=DIR the tests save what the window looks like, for a person.
void snapshot(QWidget* window, const char* name) {
  const QString dir = qEnvironmentVariable("DOR_UI_TEST_SNAPSHOTS");
  if (dir.isEmpty()) return;
  QCoreApplication::processEvents();
  window->grab().save(dir + "/" + name + ".png");
}

std::size_t removedPoints(const dor::PipelineResult& r) {
  return r.count(r.a, dor::PointLabel::Dynamic);
}

std::size_t staticPoints(const QString& dir) {
  return dor::readPcd((dir + "/static_a.pcd").toStdString()).size();
}

class Window : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::haveDisplay()) return;
    window_ = new MainWindow;
    window_->resize(1400, 900);
    window_->show();
    window_->setErrorDialogsEnabled(true);
    QSignalSpy shown(window_, &MainWindow::resultShown);
    window_->openDemo();
    test::waitUntil([&] { return shown.count() > 0; }, 180000);
    (void)QTest::qWaitForWindowExposed(window_);
    activate();
  }
  // Shortcuts reach the window only while it is active.
  static void activate() {
    window_->activateWindow();
    window_->raise();
    (void)QTest::qWaitForWindowActive(window_, 5000);
  }
  static void TearDownTestSuite() {
    delete window_;
    window_ = nullptr;
  }
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "needs an X display: run under xvfb-run";
    ASSERT_TRUE(window_->result()) << "the demo pair never showed";
  }
  // Waits for the next result after `change`.
  static bool rerun(const std::function<void()>& change) {
    QSignalSpy shown(window_, &MainWindow::resultShown);
    change();
    return test::waitUntil([&] { return shown.count() > 0 && !window_->busy(); }, 120000);
  }
  static MainWindow* window_;
};
MainWindow* Window::window_ = nullptr;

}  // namespace

TEST_F(Window, ASliderMoveReRunsTheDecisionAndRepaintsTheRemovedView) {
  auto* slider = window_->paramPanel()->slider("decision.evidence.vacated_share");
  ASSERT_NE(slider, nullptr);
  const auto before = window_->result();
  const std::size_t removedBefore = removedPoints(*before);
  const long long redBefore = countPixels(toImage(window_->viewport(ViewKind::Removed)->grabImage())).red;
  EXPECT_GT(redBefore, 0);

  // Threshold 0: every observed cluster's vacated share votes for removal.
  snapshot(window_, "demo");
  ASSERT_TRUE(rerun([&] { slider->setValue(0); }));
  snapshot(window_, "threshold-0");
  EXPECT_NE(window_->result(), before);
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.0);
  EXPECT_EQ(window_->lastRecomputed(), (std::vector<std::string>{"decision"}));
  EXPECT_GT(removedPoints(*window_->result()), removedBefore);
  const long long redAfter = countPixels(toImage(window_->viewport(ViewKind::Removed)->grabImage())).red;
  EXPECT_NE(redAfter, redBefore);  // repainted with what is now removed
  EXPECT_FALSE(window_->stageTimesText().isEmpty());

  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.5); }));
  EXPECT_EQ(removedPoints(*window_->result()), removedBefore);
}

TEST_F(Window, AnOctreeChangeReRunsOnlyChangeDetectionAndDecision) {
  auto* spin = window_->paramPanel()->spinBox("change.octree.resolution");
  ASSERT_NE(spin, nullptr);
  // With visibility on, the octree is not used: nothing but the decision is redone.
  ASSERT_TRUE(window_->params().change.visibility.enabled);
  ASSERT_TRUE(rerun([&] { spin->setValue(0.4); }));
  EXPECT_EQ(window_->lastRecomputed(), (std::vector<std::string>{"decision"}));
  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("change.visibility.enabled", 0); }));
  ASSERT_TRUE(rerun([&] { spin->setValue(0.3); }));
  EXPECT_EQ(window_->lastRecomputed(), (std::vector<std::string>{"change", "decision"}));
  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("change.visibility.enabled", 1); }));
  EXPECT_TRUE(window_->params().change.visibility.enabled);
}

TEST_F(Window, FlippingAClusterChangesTheExportAndUndoRestoresIt) {
  QTemporaryDir dir;
  ASSERT_TRUE(window_->exportOutputs(dir.filePath("before")));
  // The largest kept cluster of A.
  int id = -1;
  std::size_t size = 0;
  for (const auto& c : window_->result()->clusters) {
    if (c.frame != 0 || c.dynamic || c.indices.size() <= size) continue;
    id = c.id;
    size = c.indices.size();
  }
  ASSERT_GE(id, 0);
  window_->clusterPanel()->selectCluster(id);
  EXPECT_EQ(window_->selectedCluster(), id);
  const int undoIndex = window_->undoStack()->index();
  // Ctrl+T flips the selected cluster.
  activate();
  ASSERT_EQ(QApplication::activeWindow(), window_);
  QTest::keyClick(window_, Qt::Key_T, Qt::ControlModifier);
  ASSERT_TRUE(test::waitUntil(
      [&] {
        for (const auto& c : window_->result()->clusters)
          if (c.id == id) return c.dynamic;
        return false;
      },
      5000));
  ASSERT_TRUE(window_->exportOutputs(dir.filePath("flipped")));
  EXPECT_EQ(staticPoints(dir.filePath("before")) - staticPoints(dir.filePath("flipped")), size);
  std::ifstream in(dir.filePath("flipped/report.json").toStdString());
  const auto report = nlohmann::json::parse(in);
  bool found = false;
  for (const auto& c : report.at("clusters"))
    if (c.at("id") == id) found = c.at("decision") == "dynamic" && c.at("reason") == "removed by hand";
  EXPECT_TRUE(found);

  // Ctrl+Z undoes it.
  QTest::keyClick(window_, Qt::Key_Z, Qt::ControlModifier);
  ASSERT_TRUE(window_->exportOutputs(dir.filePath("undone")));
  EXPECT_EQ(staticPoints(dir.filePath("undone")), staticPoints(dir.filePath("before")));
  EXPECT_EQ(window_->undoStack()->index(), undoIndex);

  // A hand decision survives a re-run that keeps the clusters.
  window_->flipCluster(id);
  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.45); }));
  bool stillRemoved = false;
  for (const auto& c : window_->result()->clusters) stillRemoved |= c.id == id && c.dynamic;
  EXPECT_TRUE(stillRemoved);
  window_->undoStack()->undo();
  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.5); }));
  window_->selectCluster(-1);
}

TEST_F(Window, ScreenshotsAreWrittenAtTheChosenSize) {
  QTemporaryDir dir;
  const QString grid = dir.filePath("grid.png"), single = dir.filePath("removed.png");
  ASSERT_TRUE(window_->saveScreenshot(grid, -1, {640, 480}));
  ASSERT_TRUE(window_->saveScreenshot(single, static_cast<int>(ViewKind::Removed), {500, 400}));
  const Image g = readPng(grid.toStdString()), s = readPng(single.toStdString());
  EXPECT_EQ(g.width, 640);
  EXPECT_EQ(g.height, 480);
  EXPECT_EQ(s.width, 500);
  EXPECT_EQ(s.height, 400);
  EXPECT_GT(countPixels(g).nonBackground, g.width * g.height / 10);
  EXPECT_GT(countPixels(s).red, 0);
  // The window still draws after an offscreen render.
  EXPECT_GT(countPixels(toImage(window_->viewport(ViewKind::A)->grabImage())).nonBackground, 1000);
}

TEST_F(Window, ACorruptFileShowsAMessageAndLeavesTheWindowUsable) {
  QTemporaryDir dir;
  const QString bad = dir.filePath("broken.pcd");
  QFile f(bad);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\ngarbage\n");
  f.close();
  const auto pairBefore = window_->pair();
  QSignalSpy errors(window_, &MainWindow::errorOccurred);
  emit window_->filesDropped({bad, bad});
  ASSERT_TRUE(test::waitUntil([&] { return errors.count() > 0; }, 20000));
  EXPECT_TRUE(errors[0][0].toString().contains("broken.pcd")) << errors[0][0].toString().toStdString();
  // The message is on screen but blocks nothing.
  EXPECT_EQ(QApplication::activeModalWidget(), nullptr);
  bool boxShown = false;
  for (auto* box : window_->findChildren<QMessageBox*>())
    boxShown |= box->isVisible() && box->text().contains("broken.pcd");
  EXPECT_TRUE(boxShown);
  for (auto* box : window_->findChildren<QMessageBox*>()) box->close();
  // Same pair, still tunable.
  EXPECT_EQ(window_->pair(), pairBefore);
  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.55); }));
  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.5); }));

  // A bad preset too.
  const QString preset = dir.filePath("bad.json");
  QFile p(preset);
  ASSERT_TRUE(p.open(QIODevice::WriteOnly));
  p.write("{ not json");
  p.close();
  errors.clear();
  EXPECT_FALSE(window_->loadPreset(preset));
  EXPECT_EQ(errors.count(), 1);
  for (auto* box : window_->findChildren<QMessageBox*>()) box->close();
}

TEST_F(Window, DroppedPresetsLoadAndSavedPresetsRoundTrip) {
  QTemporaryDir dir;
  const QString path = dir.filePath("preset.json");
  dor::PipelineParams p = window_->params();
  p.decision.evidence.vacated_share = 0.6;
  {
    std::ofstream out(path.toStdString());
    out << dor::toJson(p).dump(2);
  }
  ASSERT_TRUE(rerun([&] { emit window_->filesDropped({path}); }));
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.6);
  EXPECT_DOUBLE_EQ(window_->paramPanel()->spinBox("decision.evidence.vacated_share")->value(), 0.6);
  const QString saved = dir.filePath("saved.json");
  ASSERT_TRUE(window_->savePreset(saved));
  EXPECT_DOUBLE_EQ(dor::loadParamsFile(saved.toStdString()).decision.evidence.vacated_share, 0.6);
  ASSERT_TRUE(rerun([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.5); }));
}

TEST_F(Window, CamerasMoveTogetherUnlessUnlinked) {
  auto camera = [](ViewKind k) { return window_->viewport(k)->renderer()->GetActiveCamera(); };
  window_->setCamerasLinked(true);
  camera(ViewKind::Clusters)->Azimuth(20);
  QTest::qWait(50);
  EXPECT_EQ(window_->cameraState(ViewKind::A), window_->cameraState(ViewKind::Clusters));
  EXPECT_EQ(window_->cameraState(ViewKind::Removed), window_->cameraState(ViewKind::Clusters));
  window_->setCamerasLinked(false);
  camera(ViewKind::A)->Azimuth(30);
  QTest::qWait(50);
  EXPECT_NE(window_->cameraState(ViewKind::A), window_->cameraState(ViewKind::B));
  window_->setCamerasLinked(true);
  EXPECT_EQ(window_->cameraState(ViewKind::A), window_->cameraState(ViewKind::B));
  window_->applyCameraPreset(CameraPreset::Top);
  QTest::qWait(50);
  EXPECT_EQ(window_->cameraState(ViewKind::Removed), window_->cameraState(ViewKind::A));
  window_->applyCameraPreset(CameraPreset::Home);
  QTest::qWait(50);
}

TEST_F(Window, SelectingAClusterHighlightsAndCentresIt) {
  const auto result = window_->result();
  const dor::Cluster* target = nullptr;
  for (const auto& c : result->clusters)
    if (c.dynamic && c.frame == 0) target = &c;
  ASSERT_NE(target, nullptr);
  const long long yellowBefore =
      countPixels(toImage(window_->viewport(ViewKind::Clusters)->grabImage())).highlight;
  window_->clusterPanel()->selectCluster(target->id);
  EXPECT_EQ(window_->selectedCluster(), target->id);
  const CameraState state = window_->cameraState(ViewKind::A);
  EXPECT_NEAR(state.focal[0], target->centroid.x(), 1e-3);
  EXPECT_NEAR(state.focal[1], target->centroid.y(), 1e-3);
  for (auto kind : {ViewKind::A, ViewKind::Clusters, ViewKind::Removed}) {
    const long long yellow = countPixels(toImage(window_->viewport(kind)->grabImage())).highlight;
    EXPECT_GT(yellow, yellowBefore) << viewTitle(kind);
  }
  snapshot(window_, "selected-cluster");
  window_->selectCluster(-1);
  window_->applyCameraPreset(CameraPreset::Home);
}

TEST_F(Window, ClickingAPointShowsItsIndexCoordinatesAndLabel) {
  Viewport* view = window_->viewport(ViewKind::A);
  QSignalSpy picked(window_, &MainWindow::pointPicked);
  // Click around the centre of the view until a point is hit.
  const QPoint centre = view->rect().center();
  for (int dy = 0; dy < 200 && picked.isEmpty(); dy += 7)
    for (int dx = -100; dx <= 100 && picked.isEmpty(); dx += 9)
      QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, centre + QPoint(dx, dy));
  ASSERT_FALSE(picked.isEmpty());
  const QString text = picked[0][0].toString();
  EXPECT_TRUE(text.startsWith("A point #")) << text.toStdString();
  EXPECT_TRUE(text.contains("intensity")) << text.toStdString();
  EXPECT_TRUE(text.contains("label")) << text.toStdString();
  EXPECT_TRUE(text.contains("cluster")) << text.toStdString();
}

TEST_F(Window, HelpOverlayListsTheShortcuts) {
  const QString text = window_->helpOverlay()->text();
  for (const char* key : {"Ctrl+Z", "Ctrl+O", "Ctrl+E", "Ctrl+P", "PgDown", "F1"})
    EXPECT_TRUE(text.contains(key)) << key;
  activate();
  QTest::keyClick(window_, Qt::Key_F1);
  EXPECT_TRUE(window_->helpOverlay()->isVisible());
  QTest::keyClick(window_->helpOverlay(), Qt::Key_Escape);
  EXPECT_FALSE(window_->helpOverlay()->isVisible());
}

TEST_F(Window, ColourModesAndPointSize) {
  for (auto mode : {ColourMode::Intensity, ColourMode::Label, ColourMode::Cluster, ColourMode::Height}) {
    window_->setColourMode(mode);
    EXPECT_EQ(window_->colourMode(), mode);
  }
  window_->setColourMode(ColourMode::Label);
  // Label mode: the removed points are red in Cloud A too.
  EXPECT_GT(countPixels(toImage(window_->viewport(ViewKind::A)->grabImage())).red, 0);
  snapshot(window_, "label-mode");
  window_->setColourMode(ColourMode::Intensity);
  snapshot(window_, "intensity-mode");
  window_->setColourMode(ColourMode::Height);
  EXPECT_EQ(countPixels(toImage(window_->viewport(ViewKind::A)->grabImage())).red, 0);
  const long long small = countPixels(toImage(window_->viewport(ViewKind::A)->grabImage())).nonBackground;
  window_->setPointSize(4);
  const long long large = countPixels(toImage(window_->viewport(ViewKind::A)->grabImage())).nonBackground;
  EXPECT_GT(large, small);
  window_->setPointSize(2);
  window_->setColourRange(ColourMode::Height, {-1, 1, false});
  window_->setColourRange(ColourMode::Height, {0, 1, true});
}

#ifdef DOR_HAVE_SIM
#include "dor/sim/KittiWriter.hpp"

// Last: it replaces the demo pair with a generated sequence.
TEST_F(Window, ASequenceFolderStepsThroughItsPairs) {
  QTemporaryDir dir;
  dor::sim::SceneConfig config;
  config.frames = 4;
  config.lidar.points_scale = 0.2;
  dor::sim::writeKittiSequence(dor::sim::generateSequence(config), dir.path().toStdString());
  auto source = [] {
    return QString::fromStdString(window_->pair()->a.source + " | " + window_->pair()->b.source);
  };

  QSignalSpy loaded(window_, &MainWindow::pairLoaded);
  ASSERT_TRUE(rerun([&] { emit window_->filesDropped({dir.path()}); }));
  EXPECT_TRUE(source().contains("000000.bin") && source().contains("000001.bin")) << source().toStdString();
  ASSERT_TRUE(rerun([&] { window_->nextPair(); }));
  EXPECT_TRUE(source().contains("000001.bin") && source().contains("000002.bin")) << source().toStdString();
  ASSERT_TRUE(rerun([&] { window_->setSequenceGap(2); }));
  EXPECT_TRUE(source().contains("000001.bin") && source().contains("000003.bin")) << source().toStdString();
  // The end of the sequence: no next pair with this gap.
  const int before = loaded.count();
  window_->nextPair();
  QTest::qWait(200);
  EXPECT_EQ(loaded.count(), before);
  ASSERT_TRUE(rerun([&] { window_->previousPair(); }));
  EXPECT_TRUE(source().contains("000000.bin") && source().contains("000002.bin")) << source().toStdString();
  // Re-opened from the recent-files list.
  ASSERT_FALSE(window_->recentFiles().entries().empty());
  EXPECT_EQ(window_->recentFiles().entries().front(), QStringList{QFileInfo(dir.path()).absoluteFilePath()});
  window_->setSequenceGap(1);
  QTest::qWait(100);
  test::waitUntil([] { return !window_->busy(); });
}
#endif

TEST(WindowSettings, PersistBetweenRuns) {
  if (!test::haveDisplay()) GTEST_SKIP() << "needs an X display: run under xvfb-run";
  {
    MainWindow first;
    first.show();
    first.setPointSize(4);
    first.setColourMode(ColourMode::Intensity);
    first.setCamerasLinked(false);
    first.close();
  }
  MainWindow second;
  EXPECT_EQ(second.colourMode(), ColourMode::Intensity);
  EXPECT_DOUBLE_EQ(second.pointSize(), 4);
  EXPECT_FALSE(second.camerasLinked());
  second.setCamerasLinked(true);
  second.setColourMode(ColourMode::Height);
  second.setPointSize(2);
  second.close();
}

TEST(WindowWarnings, AnOffTransformStaysWarnedAboutInTheStatusBar) {
  if (!test::haveDisplay()) GTEST_SKIP() << "needs an X display: run under xvfb-run";
  const auto right = test::smallStreetPair();
  if (!right) GTEST_SKIP() << "built without the scene generator";
  auto off = std::make_shared<dor::FramePair>(*right);
  off->b_to_a(0, 3) += 0.3;  // 30 cm of error in the ego motion
  MainWindow window;
  window.resize(1000, 700);
  window.show();
  auto showPair = [&](std::shared_ptr<const dor::FramePair> pair, const QString& name) {
    QSignalSpy shown(&window, &MainWindow::resultShown);
    window.setPair(std::move(pair), name);
    return test::waitUntil([&] { return shown.count() > 0 && !window.busy(); }, 120000);
  };
  auto* label = window.findChild<QLabel*>("warningLabel");
  ASSERT_NE(label, nullptr);

  ASSERT_TRUE(showPair(off, "off by 30 cm"));
  EXPECT_TRUE(window.warnings().join("\n").contains("B-to-A transform was off"))
      << window.warnings().join("\n").toStdString();
  EXPECT_TRUE(label->isVisible());
  EXPECT_TRUE(label->toolTip().contains("B-to-A transform was off"));

  ASSERT_TRUE(showPair(right, "right transform"));
  EXPECT_FALSE(window.warnings().join("\n").contains("B-to-A transform"));
  EXPECT_EQ(label->isVisible(), !window.warnings().isEmpty());
  window.close();
}
