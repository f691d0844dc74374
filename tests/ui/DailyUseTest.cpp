// The window in daily use (issue #11): every input option honoured, hand decisions kept per
// pair and asked about before quitting, saved for `dor run --overrides`, ground truth in view
// with a live score, picking, the gap box, parameter undo, refused empty input.
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QMessageBox>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <fstream>
#include <nlohmann/json.hpp>

#include "TestImages.hpp"
#include "TestUtil.hpp"
#include "WindowFixture.hpp"
#include "dor/core/HandDecisions.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Report.hpp"
#include "dor/ui/ClusterDetails.hpp"
#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/HandDecisionModel.hpp"
#include "dor/ui/ImageStats.hpp"
#include "dor/ui/InputPanel.hpp"
#include "dor/ui/LiveRunner.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/ParamPanel.hpp"
#include "dor/ui/Viewport.hpp"

#ifdef DOR_HAVE_SIM
#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Lidar.hpp"
#include "dor/sim/Sequence.hpp"
#endif

using namespace dor::ui;
using dor::ui::test::pixelsOf;
using dor::ui::test::toImage;

namespace {

const QString kKitti = QString(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";

// A generated four-frame sequence in KITTI layout (scans, poses, times, labels, IMU), shared by
// the tests.
class Daily : public testing::Test {
 protected:
  static void SetUpTestSuite() {
#ifdef DOR_HAVE_SIM
    dir_ = new QTemporaryDir;
    dor::sim::writeKittiSequence(dor::sim::generateSequence(config()), dir_->path().toStdString());
#endif
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "needs an X display: run under xvfb-run";
    if (!dir_) GTEST_SKIP() << "built without the scene generator";
    window_ = test::openTestWindow();
    ASSERT_TRUE(window_);
    window_->runner()->setDebounceMs(0);
  }
  void TearDown() override {
    test::closeTestWindow(window_, tmp_.path());  // the tests decide by hand and need not save
  }
  static QString sequence() {
    return dir_->path();
  }
#ifdef DOR_HAVE_SIM
  static dor::sim::SceneConfig config() {
    dor::sim::SceneConfig config;
    config.frames = 4;
    config.lidar.points_scale = 0.2;
    return config;
  }
#endif
  static QString scan(int i) {
    return dir_->path() + QString("/velodyne/%1.bin").arg(i, 6, 10, QChar('0'));
  }
  // Waits for the next shown result after `change`.
  bool shown(const std::function<void()>& change) {
    QSignalSpy spy(window_.get(), &MainWindow::resultShown);
    change();
    return test::waitUntil([&] { return spy.count() > 0 && !window_->busy(); }, 180000);
  }
  bool loaded(const std::function<void()>& change) {
    QSignalSpy spy(window_.get(), &MainWindow::pairLoaded);
    QSignalSpy errors(window_.get(), &MainWindow::errorOccurred);
    change();
    const bool ok =
        test::waitUntil([&] { return (spy.count() > 0 || errors.count() > 0) && !window_->busy(); }, 180000);
    return ok && spy.count() > 0;
  }
  const dor::Cluster* largestKept() const {
    const dor::Cluster* best = nullptr;
    for (const auto& c : window_->result()->clusters)
      if (c.frame == 0 && !c.dynamic && c.part_of < 0 && (!best || c.indices.size() > best->indices.size()))
        best = &c;
    return best;
  }
  bool removedNow(const std::vector<int>& points) const {
    const int id = dor::findDecidedCluster(*window_->result(), {0, points, true});
    for (const auto& c : window_->result()->clusters)
      if (c.id == id) return c.dynamic;
    return false;
  }

  static QTemporaryDir* dir_;
  std::unique_ptr<MainWindow> window_;
  QTemporaryDir tmp_;
};
QTemporaryDir* Daily::dir_ = nullptr;

double translation(const dor::FramePair& pair) {
  return pair.b_to_a.topRightCorner<3, 1>().norm();
}

// Writes an ascii PCD of `cloud` with a VIEWPOINT (tx ty tz qw qx qy qz).
void writePcdWithViewpoint(const std::string& path, const dor::Cloud& cloud, const std::string& viewpoint) {
  std::ofstream out(path);
  out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH "
      << cloud.size() << "\nHEIGHT 1\nVIEWPOINT " << viewpoint << "\nPOINTS " << cloud.size()
      << "\nDATA ascii\n";
  for (const auto& p : cloud) out << p.x << " " << p.y << " " << p.z << " " << p.intensity << "\n";
}

}  // namespace

// MainWindow::openInputs takes what `dor run` and `--headless` take; each option must reach the
// pair the window shows.
TEST_F(Daily, EveryInputOptionIsHonouredInWindowMode) {
  const std::string a = scan(0).toStdString(), b = scan(1).toStdString();
  const std::string imu = (sequence() + "/imu.csv").toStdString();
  const auto times = [&] {
    std::ifstream in((sequence() + "/times.txt").toStdString());
    double t0 = 0, t1 = 0, t2 = 0;
    in >> t0 >> t1 >> t2;
    return std::array<double, 3>{t0, t1, t2};
  }();
  auto open = [&](const dor::InputSpec& spec) {
    EXPECT_TRUE(loaded([&] { window_->openInputs(spec); }));
    return window_->pair();
  };
  dor::InputSpec base;
  base.a = a;
  base.b = b;

  // --imu with --time-a / --time-b: the transform integrates the IMU over those times.
  dor::InputSpec imuSpec = base;
  imuSpec.imu = imu;
  imuSpec.time_a = times[0];
  imuSpec.time_b = times[1];
  auto pair = open(imuSpec);
  EXPECT_EQ(pair->transform.source, "IMU");
  const double oneGap = translation(*pair);
  EXPECT_GT(oneGap, 0.2);
  EXPECT_DOUBLE_EQ(*pair->b.timestamp, times[1]);
  // --time-b twice as far: twice the motion.
  imuSpec.time_b = times[2];
  pair = open(imuSpec);
  EXPECT_NEAR(translation(*pair), 2 * oneGap, 0.1 * oneGap);
  // --time-a moves the other end.
  imuSpec.time_a = times[1];
  pair = open(imuSpec);
  EXPECT_NEAR(translation(*pair), oneGap, 0.1 * oneGap);

  // --align: each choice.
  dor::InputSpec align = base;
  align.align = dor::InputSpec::Align::Off;
  pair = open(align);
  EXPECT_EQ(pair->transform.source, "identity");
  EXPECT_FALSE(pair->transform.registered);
  align.align = dor::InputSpec::Align::Register;
  pair = open(align);
  EXPECT_TRUE(pair->transform.registered);
  EXPECT_EQ(pair->transform.source, "registration");
  EXPECT_GT(pair->transform.fitness, 0.5);
  EXPECT_TRUE(window_->inputPanel()->transformText().contains("fitness"))
      << window_->inputPanel()->transformText().toStdString();
  align.align = dor::InputSpec::Align::Identity;
  pair = open(align);
  EXPECT_TRUE(pair->b_to_a.isIdentity());
  EXPECT_EQ(window_->inputPanel()->align(), dor::InputSpec::Align::Identity);
  // --pose-b-to-a, and refined.
  QFile pose(tmp_.filePath("pose.txt"));
  ASSERT_TRUE(pose.open(QIODevice::WriteOnly));
  pose.write("1 0 0 0.5\n0 1 0 0\n0 0 1 0\n");
  pose.close();
  dor::InputSpec posed = base;
  posed.pose_b_to_a = pose.fileName().toStdString();
  pair = open(posed);
  EXPECT_EQ(pair->transform.source, "pose file");
  EXPECT_DOUBLE_EQ(pair->b_to_a(0, 3), 0.5);
  posed.align = dor::InputSpec::Align::Refine;
  pair = open(posed);
  EXPECT_EQ(pair->transform.source, "pose file, refined by registration");

  // --viewpoint and --sensor-origin, on PCDs that carry a VIEWPOINT.
  const auto frameA = dor::readKittiBin(a), frameB = dor::readKittiBin(b);
  const std::string pcdA = tmp_.filePath("a.pcd").toStdString(), pcdB = tmp_.filePath("b.pcd").toStdString();
  writePcdWithViewpoint(pcdA, *frameA.cloud, "1 2 3 1 0 0 0");
  writePcdWithViewpoint(pcdB, *frameB.cloud, "1.5 2 3 1 0 0 0");
  dor::InputSpec viewpoint;
  viewpoint.a = pcdA;
  viewpoint.b = pcdB;
  viewpoint.viewpoint = dor::InputSpec::Viewpoint::Pose;
  pair = open(viewpoint);
  EXPECT_EQ(pair->transform.source, "PCD viewpoints");
  EXPECT_NEAR(pair->b_to_a(0, 3), 0.5, 1e-6);
  viewpoint.viewpoint = dor::InputSpec::Viewpoint::Origin;
  viewpoint.align = dor::InputSpec::Align::Off;
  pair = open(viewpoint);
  EXPECT_TRUE(pair->a.sensor_origin.isApprox(Eigen::Vector3f(1, 2, 3)));
  EXPECT_TRUE(pair->b.sensor_origin.isApprox(Eigen::Vector3f(1.5, 2, 3)));
  dor::InputSpec origin = base;
  origin.sensor_origin = Eigen::Vector3f(0, 0, 1.7f);
  origin.align = dor::InputSpec::Align::Off;
  pair = open(origin);
  EXPECT_TRUE(pair->a.sensor_origin.isApprox(Eigen::Vector3f(0, 0, 1.7f)));

  // A sequence keeps its options when stepping: --align identity on the next pair too.
  dor::InputSpec seq;
  seq.kitti = sequence().toStdString();
  seq.index_a = 0;
  seq.index_b = 1;
  seq.align = dor::InputSpec::Align::Identity;
  pair = open(seq);
  EXPECT_TRUE(pair->b_to_a.isIdentity());
  EXPECT_TRUE(loaded([&] { window_->nextPair(); }));
  EXPECT_TRUE(window_->pair()->b_to_a.isIdentity());
  EXPECT_NE(window_->pair()->a.source.find("000001.bin"), std::string::npos);
  // The alignment choice in the window loads the pair again with it.
  EXPECT_TRUE(loaded([&] { window_->setAlign(dor::InputSpec::Align::Off); }));
  EXPECT_EQ(window_->pair()->transform.source, "sequence poses");
  EXPECT_EQ(window_->inputSpec().align, dor::InputSpec::Align::Off);
}

TEST_F(Daily, HandDecisionsAreKeptPerPairAndRestored) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  const dor::Cluster* target = largestKept();
  ASSERT_NE(target, nullptr);
  const std::vector<int> points = target->indices;
  window_->flipCluster(target->id);
  ASSERT_TRUE(removedNow(points));
  // Next pair: another A, the decision stays with pair 0-1.
  ASSERT_TRUE(shown([&] { window_->nextPair(); }));
  EXPECT_TRUE(window_->handDecisions()->decisions().empty());
  // Back: it is applied again.
  ASSERT_TRUE(shown([&] { window_->previousPair(); }));
  EXPECT_EQ(window_->handDecisions()->decisions().size(), 1u);
  EXPECT_TRUE(removedNow(points));
  // And after reopening the sequence from scratch.
  ASSERT_TRUE(shown([&] { window_->openDemo(); }));
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  EXPECT_TRUE(removedNow(points));
  // The undo stack still holds the step: undo brings the pipeline's decision back.
  window_->undoStack()->undo();
  EXPECT_FALSE(removedNow(points));
}

TEST_F(Daily, QuittingWithUnsavedDecisionsAsksFirst) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  window_->flipCluster(largestKept()->id);
  QString asked;
  auto answer = [&](const QString& button) {
    QTimer::singleShot(300, [&asked, button] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box) return;
      asked = box->text();
      for (auto* b : box->buttons())
        if (b->text() == button) b->click();
    });
  };
  answer("Cancel");
  window_->close();
  EXPECT_TRUE(asked.contains("neither saved nor exported")) << asked.toStdString();
  EXPECT_TRUE(window_->isVisible());
  // Exported: no question.
  ASSERT_TRUE(window_->exportOutputs(tmp_.filePath("out")));
  EXPECT_TRUE(window_->handDecisions()->unsavedPairs().isEmpty());
  asked.clear();
  window_->flipCluster(largestKept()->id);
  answer("Quit without saving");
  window_->close();
  EXPECT_FALSE(asked.isEmpty());
  EXPECT_FALSE(window_->isVisible());
  window_.reset();
}

TEST_F(Daily, SavedDecisionsLoadInTheWindowAndInDorRun) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  const dor::Cluster* target = largestKept();
  const std::vector<int> points = target->indices;
  window_->flipCluster(target->id);
  const QString exported = tmp_.filePath("gui");
  ASSERT_TRUE(window_->exportOutputs(exported));
  ASSERT_TRUE(QFileInfo::exists(exported + "/overrides.json"));

  // dor run --overrides on the same pair writes what the window exported.
  const std::string cli = tmp_.filePath("cli").toStdString();
  const auto r =
      test::run(std::string(DOR_BIN) + " run --kitti " + sequence().toStdString() + " --pair 0 1 --out " +
                cli + " --overrides " + exported.toStdString() + "/overrides.json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(dor::readLabels(cli + "/labels_a.bin"),
            dor::readLabels((exported + "/labels_a.bin").toStdString()));
  EXPECT_EQ(dor::readLabels(cli + "/labels_b.bin"),
            dor::readLabels((exported + "/labels_b.bin").toStdString()));

  // Saved, undone, loaded again (undoably).
  const QString saved = tmp_.filePath("saved.json");
  ASSERT_TRUE(window_->saveHandDecisions(saved));
  window_->undoStack()->undo();
  ASSERT_FALSE(removedNow(points));
  ASSERT_TRUE(window_->loadHandDecisions(saved));
  EXPECT_TRUE(removedNow(points));
  // A dropped decision file is recognised as one.
  window_->undoStack()->undo();
  emit window_->filesDropped({saved});
  EXPECT_TRUE(removedNow(points));
}

TEST_F(Daily, GroundTruthColoursTheViewsAndScoresLive) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  ASSERT_TRUE(window_->truth()->any()) << "the sequence's labels/ were not found";
  const QString before = window_->scoreText();
  EXPECT_TRUE(before.contains("SA") && before.contains("DA") && before.contains("AA") &&
              before.contains("IoU"))
      << before.toStdString();
  window_->setColourMode(ColourMode::Truth);
  EXPECT_EQ(window_->colourMode(), ColourMode::Truth);
  EXPECT_GT(pixelsOf(toImage(window_->viewport(ViewKind::A)->grabImage()), colours::kMissed), 0)
      << "no truly moving point in magenta";
  window_->setColourMode(ColourMode::Outcome);
  const Image outcome = toImage(window_->viewport(ViewKind::A)->grabImage());
  EXPECT_GT(pixelsOf(outcome, colours::kRemoved), 0) << "no moving point removed";
  // Removing everything judged: the score follows the slider.
  ASSERT_TRUE(shown([&] { window_->paramPanel()->slider("decision.evidence.vacated_share")->setValue(0); }));
  EXPECT_NE(window_->scoreText(), before);
  EXPECT_GT(pixelsOf(toImage(window_->viewport(ViewKind::A)->grabImage()), colours::kWronglyRemoved), 0);
  window_->setColourMode(ColourMode::Height);
}

TEST_F(Daily, EachFramesEstimatedSamplingIsShownAsTheReportGivesIt) {
#ifdef DOR_HAVE_SIM
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  const auto result = window_->result();
  const QString text = window_->inputPanel()->samplingText();
  EXPECT_EQ(text,
            "A: " + resolutionText(result->resolution[0]) + "\nB: " + resolutionText(result->resolution[1]));
  // What the generator cast: its azimuth step, found again from the points.
  const double step = 360.0 / dor::sim::azimuthColumns(config().lidar);
  const auto report = dor::makeReport(*window_->pair(), *result, window_->params());
  for (const char* frame : {"a", "b"}) {
    const auto& r = report.at("resolution").at(frame);
    EXPECT_EQ(r.at("source"), "estimated from the data") << frame;
    EXPECT_NEAR(r.at("azimuth_deg").get<double>(), step, 0.05 * step) << frame;
    EXPECT_TRUE(text.contains(QString("azimuth %1°").arg(r.at("azimuth_deg").get<double>(), 0, 'f', 3)))
        << text.toStdString();
  }
  // A value in the parameters wins over the estimate, and the panel says so.
  ASSERT_TRUE(shown([&] { window_->paramPanel()->setValue("change.visibility.image_azimuth_deg", 0.5); }));
  EXPECT_TRUE(window_->inputPanel()->samplingText().startsWith("A: azimuth 0.500°"))
      << window_->inputPanel()->samplingText().toStdString();
  EXPECT_TRUE(window_->inputPanel()->samplingText().contains("parameters"))
      << window_->inputPanel()->samplingText().toStdString();
#endif
}

TEST_F(Daily, TheKittiPairShowsItsTruthAndScore) {
  if (!QFileInfo::exists(kKitti + "/labels/000000.label"))
    GTEST_SKIP() << "no KITTI data at " << kKitti.toStdString();
  ASSERT_TRUE(shown([&] { window_->openSequence(kKitti, 0); }));
  ASSERT_EQ(window_->truth()->a.size(), window_->pair()->a.size());
  const QString score = window_->scoreText();
  EXPECT_TRUE(score.startsWith("A: SA")) << score.toStdString();
  // The motorcyclist (class 255) is there in the truth view.
  window_->setColourMode(ColourMode::Truth);
  EXPECT_GT(pixelsOf(toImage(window_->viewport(ViewKind::A)->grabImage()), colours::kMissed), 0);
  // The score moves with the parameters: with nothing removed DA drops to 0.
  ASSERT_TRUE(shown([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 1.0); }));
  ASSERT_TRUE(shown([&] { window_->paramPanel()->setValue("decision.motion.enabled", 0); }));
  EXPECT_NE(window_->scoreText(), score);
  window_->setColourMode(ColourMode::Height);
}

TEST_F(Daily, ClickingAPointSelectsItsClusterAndMarksIt) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  ASSERT_TRUE(test::waitUntil([&] { return window_->clusterPanel()->rowCount() > 0; }, 5000));
  Viewport* view = window_->viewport(ViewKind::Clusters);
  const QPoint centre = view->rect().center();
  // Click around until a clustered point is hit.
  for (int dy = -150; dy < 200 && window_->selectedCluster() < 0; dy += 6)
    for (int dx = -200; dx <= 200 && window_->selectedCluster() < 0; dx += 8)
      QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, centre + QPoint(dx, dy));
  ASSERT_GE(window_->selectedCluster(), 0);
  const QString info = window_->pointInfo();
  EXPECT_TRUE(info.contains(QString("cluster %1").arg(window_->selectedCluster()))) << info.toStdString();
  EXPECT_EQ(window_->clusterPanel()->selectedCluster(), window_->selectedCluster());
  EXPECT_TRUE(window_->clusterPanel()->details()->heading().contains(
      QString("Cluster %1").arg(window_->selectedCluster())));
  EXPECT_GT(pixelsOf(toImage(view->grabImage()), colours::kMarker), 0) << "no marker at the picked point";
  // New data: the point's info and marker go.
  ASSERT_TRUE(shown([&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.45); }));
  EXPECT_TRUE(window_->pointInfo().isEmpty());
  EXPECT_EQ(pixelsOf(toImage(view->grabImage()), colours::kMarker), 0);
}

TEST_F(Daily, TheGapBoxFollowsTheSequenceAndPageKeysStepWhateverHasFocus) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  QSpinBox* gap = window_->gapBox();
  EXPECT_TRUE(gap->isEnabled());
  EXPECT_EQ(gap->maximum(), 3);  // four scans
  EXPECT_FALSE(window_->setSequenceGap(12));
  EXPECT_EQ(gap->value(), 1);
  // PgDown with the gap box focused steps the pair; the gap stays.
  window_->activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(window_.get(), 5000));
  gap->setFocus();
  ASSERT_TRUE(test::waitUntil([&] { return gap->hasFocus(); }, 2000));
  ASSERT_TRUE(shown([&] { QTest::keyClick(gap, Qt::Key_PageDown); }));
  EXPECT_EQ(gap->value(), 1);
  EXPECT_NE(window_->pair()->a.source.find("000001.bin"), std::string::npos) << window_->pair()->a.source;
  ASSERT_TRUE(shown([&] { QTest::keyClick(gap, Qt::Key_PageUp); }));
  EXPECT_NE(window_->pair()->a.source.find("000000.bin"), std::string::npos);
  // A typed gap beyond the sequence is clamped by the box.
  gap->setValue(12);
  EXPECT_EQ(gap->value(), 3);
  ASSERT_TRUE(test::waitUntil([&] { return !window_->busy(); }));
  EXPECT_NE(window_->pair()->b.source.find("000003.bin"), std::string::npos) << window_->pair()->b.source;
}

TEST_F(Daily, ParameterChangesAreUndoneOnTheSameStack) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  const auto removedBefore = window_->result()->count(window_->result()->a, dor::PointLabel::Dynamic);
  ASSERT_TRUE(shown([&] { window_->paramPanel()->slider("decision.evidence.vacated_share")->setValue(0); }));
  EXPECT_GT(window_->result()->count(window_->result()->a, dor::PointLabel::Dynamic), removedBefore);
  // A hand decision after it, then both undone in turn.
  window_->flipCluster(window_->result()->clusters.front().id);
  window_->undoStack()->undo();  // the flip
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.0);
  ASSERT_TRUE(shown([&] { window_->undoStack()->undo(); }));  // the slider
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.5);
  EXPECT_DOUBLE_EQ(window_->paramPanel()->spinBox("decision.evidence.vacated_share")->value(), 0.5);
  EXPECT_EQ(window_->result()->count(window_->result()->a, dor::PointLabel::Dynamic), removedBefore);
  ASSERT_TRUE(shown([&] { window_->undoStack()->redo(); }));
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.0);
  // A preset is one step too.
  ASSERT_TRUE(shown([&] { window_->applyPreset("vlp-16"); }));
  EXPECT_EQ(window_->params().cluster.min_size, 5);
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.5);  // over the defaults
  ASSERT_TRUE(shown([&] { window_->undoStack()->undo(); }));
  EXPECT_EQ(window_->params().cluster.min_size, dor::PipelineParams{}.cluster.min_size);
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.0);
}

TEST_F(Daily, ScreenshotsLargerThanTheViewScalePointsAndText) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  const QString small = tmp_.filePath("small.png"), large = tmp_.filePath("large.png");
  const QSize onScreen = window_->viewport(ViewKind::A)->size();
  ASSERT_TRUE(window_->saveScreenshot(small, 0, onScreen));
  ASSERT_TRUE(window_->saveScreenshot(large, 0, onScreen * 3));
  const PixelCounts s = countPixels(readPng(small.toStdString())),
                    l = countPixels(readPng(large.toStdString()));
  // Three times the size, points three times as wide: about the same share of the image covered.
  const double shareSmall = static_cast<double>(s.nonBackground) / static_cast<double>(s.total);
  const double shareLarge = static_cast<double>(l.nonBackground) / static_cast<double>(l.total);
  EXPECT_GT(shareLarge, 0.6 * shareSmall);
}

TEST_F(Daily, AnEmptyFrameIsRefusedWithItsName) {
  ASSERT_TRUE(shown([&] { window_->openSequence(sequence(), 0); }));
  const auto before = window_->pair();
  const QString empty = tmp_.filePath("empty.bin");
  QFile f(empty);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.close();
  QSignalSpy errors(window_.get(), &MainWindow::errorOccurred);
  window_->openPair(scan(0), empty);
  ASSERT_TRUE(test::waitUntil([&] { return errors.count() > 0; }, 30000));
  EXPECT_TRUE(errors[0][0].toString().contains("empty.bin: no points"))
      << errors[0][0].toString().toStdString();
  EXPECT_EQ(window_->pair(), before);
}

TEST_F(Daily, ToolBarActionsAndTheWindowHaveTheirIcons) {
  auto drawn = [](const QIcon& icon) {
    const QImage image = icon.pixmap(24, 24).toImage().convertToFormat(QImage::Format_ARGB32);
    int opaque = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) opaque += qAlpha(image.pixel(x, y)) > 128;
    return opaque;
  };
  EXPECT_GT(drawn(window_->windowIcon()), 100);
  int withIcons = 0;
  for (auto* bar : window_->findChildren<QToolBar*>())
    for (auto* action : bar->actions()) {
      if (action->isSeparator() || action->icon().isNull()) continue;
      EXPECT_GT(drawn(action->icon()), 20) << action->text().toStdString();
      ++withIcons;
    }
  EXPECT_GE(withIcons, 12);
}
