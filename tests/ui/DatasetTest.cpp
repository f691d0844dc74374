// The window on whole datasets (issue #13): a ROS bag opened through its topics and stepped
// through like a sequence folder, and a `dor clean` output folder opened as its run.
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTimer>
#include <fstream>
#include <nlohmann/json.hpp>

#include "TestUtil.hpp"
#include "WindowFixture.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/ui/DatasetInputs.hpp"
#include "dor/ui/LiveRunner.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/PairLoader.hpp"

#ifdef DOR_HAVE_SIM
#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Sequence.hpp"
#endif
#ifdef DOR_HAVE_BAG
#include "../bag/BagWriter.hpp"
#endif

using namespace dor::ui;

namespace {

// A generated four-scan drive, as a KITTI folder and (with bag support) as a bag.
class Dataset : public testing::Test {
 protected:
  static void SetUpTestSuite() {
#ifdef DOR_HAVE_SIM
    dir_ = new QTemporaryDir;
    dor::sim::SceneConfig config;
    config.frames = 4;
    config.lidar.points_scale = 0.2;
    const auto drive = dor::sim::generateSequence(config);
    dor::sim::writeKittiSequence(drive, kitti().toStdString());
#ifdef DOR_HAVE_BAG
    dor::bag::test::writeBag(drive, bag().toStdString());
#endif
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
    window_->loader()->setGap(1);  // not the gap an earlier test left in the settings
  }
  void TearDown() override {
    test::closeTestWindow(window_);
  }
  static QString kitti() {
    return dir_->filePath("seq");
  }
  static QString bag() {
    return dir_->filePath("drive.bag");
  }
  // Waits for the pair (and its result) that `change` asks for; false on an error.
  bool shown(const std::function<void()>& change) {
    QSignalSpy spy(window_.get(), &MainWindow::resultShown);
    QSignalSpy errors(window_.get(), &MainWindow::errorOccurred);
    change();
    const bool ok =
        test::waitUntil([&] { return (spy.count() > 0 || errors.count() > 0) && !window_->busy(); }, 180000);
    if (errors.count() > 0) ADD_FAILURE() << errors.front().front().toString().toStdString();
    return ok && spy.count() > 0 && errors.count() == 0;
  }

  static QTemporaryDir* dir_;
  std::unique_ptr<MainWindow> window_;
};
QTemporaryDir* Dataset::dir_ = nullptr;

}  // namespace

TEST(BagChoice, OffersTheBusiestCloudTopicAndTfUnlessChosenBefore) {
  const std::vector<BagTopic> topics = {{"/odom", "nav_msgs/Odometry", 40},
                                        {"/points", "sensor_msgs/PointCloud2", 40},
                                        {"/points_raw", "sensor_msgs/PointCloud2", 400},
                                        {"/tf", "tf2_msgs/TFMessage", 900},
                                        {"/tf_static", "tf2_msgs/TFMessage", 1}};
  const auto first = defaultBagChoice("a.bag", topics);
  EXPECT_EQ(first.file, "a.bag");
  EXPECT_EQ(first.topic, "/points_raw");
  EXPECT_EQ(first.poseTopic, "/tf");
  const auto again = defaultBagChoice("a.bag", topics, {"a.bag", "/points", "/odom"});
  EXPECT_EQ(again.topic, "/points");
  EXPECT_EQ(again.poseTopic, "/odom");
  // "none" chosen before stays none; a topic the bag lacks is not offered.
  EXPECT_EQ(defaultBagChoice("a.bag", topics, {"a.bag", "/points", ""}).poseTopic, "");
  EXPECT_EQ(defaultBagChoice("b.bag", topics, {"a.bag", "/lidar", "/odom"}).topic, "/points_raw");
  const auto odometryOnly = defaultBagChoice("c.bag", {topics[0], topics[1]});
  EXPECT_EQ(odometryOnly.poseTopic, "/odom");
  EXPECT_EQ(defaultBagChoice("d.bag", {topics[1]}).poseTopic, "");
  EXPECT_EQ(defaultBagChoice("e.bag", {topics[0]}).topic, "");
}

TEST(CleanedRun, ReadsTheInputParametersAndRangeOfARun) {
  QTemporaryDir dir;
  const auto write = [&](const std::string& text) {
    std::ofstream(dir.filePath("clean.json").toStdString()) << text;
  };
  EXPECT_FALSE(isCleanedRun(dir.path()));
  write(R"({"input": {"bag": "/d/drive.bag", "topic": "/points", "pose_topic": "/odom"}, "first": 3,
            "last": 9, "gap": 2, "map_voxel": 0.1, "parameters": {"cluster": {"tolerance": 0.4}}})");
  ASSERT_TRUE(isCleanedRun(dir.path()));
  const auto run = readCleanedRun(dir.path());
  EXPECT_TRUE(run.kitti.isEmpty());
  EXPECT_EQ(run.bag.file, "/d/drive.bag");
  EXPECT_EQ(run.bag.topic, "/points");
  EXPECT_EQ(run.bag.poseTopic, "/odom");
  EXPECT_EQ(run.first, 3);
  EXPECT_EQ(run.gap, 2);
  EXPECT_DOUBLE_EQ(run.params.cluster.tolerance, 0.4);
  const auto problem = [&](const std::string& text) {
    write(text);
    try {
      readCleanedRun(dir.path());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string path = dir.filePath("clean.json").toStdString();
  EXPECT_EQ(problem(R"({"input": {}, "first": 0, "gap": 1, "parameters": {}})"),
            path + ": names no input (kitti or bag)");
  EXPECT_NE(problem(R"({"input": {"kitti": "/s"}, "first": 0, "gap": 1, "parameters": {"nope": 1}})")
                .find(path + ": "),
            std::string::npos);
  EXPECT_EQ(problem("{").rfind(path + ": not valid JSON", 0), 0u);
}

TEST_F(Dataset, ABagOpensThroughItsTopicsAndStepsLikeASequence) {
  if (!bagsSupported()) GTEST_SKIP() << "built without ROS bag support (librosbag-storage-dev)";
  // Dropping the bag asks for its topics; the dialog offers the clouds and the poses it holds.
  QStringList scanTopics, poseTopics;
  QTimer::singleShot(0, [&] {
    test::waitUntil([] { return QApplication::activeModalWidget() != nullptr; }, 30000);
    auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
    ASSERT_TRUE(dialog);
    auto* scans = dialog->findChild<QComboBox*>("scanTopic");
    auto* poses = dialog->findChild<QComboBox*>("poseTopic");
    for (int i = 0; i < scans->count(); ++i) scanTopics << scans->itemData(i).toString();
    for (int i = 0; i < poses->count(); ++i) poseTopics << poses->itemData(i).toString();
    poses->setCurrentIndex(poses->findData("/odom"));
    dialog->accept();
  });
  ASSERT_TRUE(shown([&] { window_->handleFiles({bag()}); }));
  EXPECT_EQ(scanTopics, QStringList{"/points"});
  EXPECT_EQ(poseTopics, (QStringList{"", "/odom", "/tf", "/tf_static"}));
  ASSERT_TRUE(window_->loader()->bag());
  EXPECT_EQ(window_->loader()->bag()->poseTopic, "/odom");
  EXPECT_TRUE(window_->windowTitle().contains("drive.bag pair 0 1")) << window_->windowTitle().toStdString();
  const auto fromKitti = dor::loadFramePair([&] {
    dor::InputSpec spec;
    spec.kitti = kitti().toStdString();
    return spec;
  }());
  EXPECT_EQ(window_->pair()->a.size(), fromKitti.a.size());
  EXPECT_EQ(window_->pair()->transform.source, "sequence poses");
  // The odometry gives the LiDAR's motion: the same as the folder's poses, to rounding.
  EXPECT_LT((window_->pair()->b_to_a - fromKitti.b_to_a).norm(), 1e-3);

  // Stepping, the gap box bounded by the bag's four scans, as for a folder.
  ASSERT_TRUE(shown([&] { window_->nextPair(); }));
  EXPECT_EQ(window_->inputSpec().index_a, 1u);
  EXPECT_EQ(window_->pair()->a.source, bag().toStdString() + " /points #1");
  EXPECT_EQ(window_->gapBox()->maximum(), 3);
  EXPECT_FALSE(window_->setSequenceGap(4));
  ASSERT_TRUE(shown([&] { EXPECT_TRUE(window_->setSequenceGap(2)); }));
  EXPECT_EQ(window_->inputSpec().index_b, window_->inputSpec().index_a + 2);
  ASSERT_TRUE(window_->loader()->bag());  // still the bag, its topics
  EXPECT_EQ(window_->loader()->bag()->topic, "/points");
}

TEST_F(Dataset, AFaultyBagIsRefusedWithItsName) {
  if (!bagsSupported()) GTEST_SKIP() << "built without ROS bag support (librosbag-storage-dev)";
  QSignalSpy errors(window_.get(), &MainWindow::errorOccurred);
  window_->openBag({bag(), "/velodyne", ""});
  ASSERT_TRUE(test::waitUntil([&] { return errors.count() > 0 && !window_->busy(); }));
  EXPECT_TRUE(errors.front().front().toString().contains(bag() + ": no topic '/velodyne'"))
      << errors.front().front().toString().toStdString();
  errors.clear();
  const QString broken = dir_->filePath("broken.bag");
  std::ofstream(broken.toStdString()) << "not a bag";
  window_->handleFiles({broken});
  ASSERT_EQ(errors.count(), 1);
  EXPECT_TRUE(errors.front().front().toString().startsWith(broken))
      << errors.front().front().toString().toStdString();
}

// Opening what `dor clean` wrote shows its run: its parameters, its gap, its first scan, and the
// same labels as it wrote for that scan.
TEST_F(Dataset, ADorCleanFolderOpensAsItsRun) {
  const QString out = dir_->filePath("cleaned");
  const auto r = test::run(std::string(DOR_BIN) + " clean --kitti " + kitti().toStdString() +
                           " --from 1 --gap 2 --preset paper-faithful --out " + out.toStdString());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(shown([&] { window_->handleFiles({out}); }));
  EXPECT_FALSE(window_->params().change.visibility.enabled);
  EXPECT_EQ(window_->inputSpec().index_a, 1u);
  EXPECT_EQ(window_->inputSpec().index_b, 3u);
  EXPECT_EQ(window_->result()->a.labels, dor::readLabels((out + "/labels/000001.bin").toStdString()));
  // A bad clean.json is named.
  QSignalSpy errors(window_.get(), &MainWindow::errorOccurred);
  std::ofstream((out + "/clean.json").toStdString()) << "{";
  window_->handleFiles({out});
  ASSERT_EQ(errors.count(), 1);
  EXPECT_TRUE(errors.front().front().toString().contains("clean.json: not valid JSON"));
}
