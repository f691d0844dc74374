// dor-gui --headless on the demo pair: the five PNGs exist, have the requested size and show
// content; the removed objects are red in removed.png. Images are checked by structure, not
// bytes: software and hardware renderers differ.
#include <gtest/gtest.h>

#include <QFileInfo>
#include <QTemporaryDir>
#include <fstream>
#include <nlohmann/json.hpp>

#include "TestImages.hpp"
#include "TestPairs.hpp"
#include "TestUtil.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/ui/ImageStats.hpp"

using namespace dor::ui;

namespace {

class Headless : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::haveDisplay()) return;
    dir_ = new QTemporaryDir;
    const std::string cmd =
        std::string(DOR_GUI_EXE) + " --headless --size 800x600 --out " + dir_->filePath("demo").toStdString();
    result_ = new test::Run(test::run(cmd));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete result_;
    dir_ = nullptr;
    result_ = nullptr;
  }
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "needs an X display: run under xvfb-run";
  }
  static std::string path(const char* name) { return dir_->filePath(QString("demo/") + name).toStdString(); }

  static QTemporaryDir* dir_;
  static test::Run* result_;
};
QTemporaryDir* Headless::dir_ = nullptr;
test::Run* Headless::result_ = nullptr;

}  // namespace

TEST_F(Headless, ExitsWithZeroAndWritesWhatDorRunWrites) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  for (const char* name : {"static_a.pcd", "dynamic_a.pcd", "labels_a.bin", "labels_b.bin", "report.json"})
    EXPECT_TRUE(QFileInfo::exists(QString::fromStdString(path(name)))) << name;
  std::ifstream in(path("report.json"));
  const auto report = nlohmann::json::parse(in);
  EXPECT_GT(report.at("counts").at("a").at("dynamic").get<int>(), 0);
}

TEST_F(Headless, EveryImageHasTheRequestedSizeAndContent) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  for (const char* name : {"a.png", "b.png", "clusters.png", "removed.png", "grid.png"}) {
    const Image image = readPng(path(name));
    EXPECT_EQ(image.width, 800) << name;
    EXPECT_EQ(image.height, 600) << name;
    const PixelCounts counts = countPixels(image);
    // Points cover a good part of the view, the background the rest.
    EXPECT_GT(counts.nonBackground, counts.total / 10) << name;
    EXPECT_LT(counts.nonBackground, counts.total * 9 / 10) << name;
  }
}

TEST_F(Headless, RemovedObjectsAreRedOnlyInTheRemovedView) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const PixelCounts removed = countPixels(readPng(path("removed.png")));
  EXPECT_GT(removed.red, 30) << "no saturated red in removed.png";
  // The height-coloured cloud view has no saturated red.
  EXPECT_EQ(countPixels(readPng(path("a.png"))).red, 0);
  // The grid holds the removed view in its bottom-right quadrant.
  const Image grid = readPng(path("grid.png"));
  long long redBottomRight = 0, redElsewhere = 0;
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      if (isRemovedRed(grid.at(x, y)))
        (x >= grid.width / 2 && y >= grid.height / 2 ? redBottomRight : redElsewhere)++;
  EXPECT_GT(redBottomRight, 10);
  EXPECT_EQ(redElsewhere, 0);
}

// A close call is boxed in violet in the removed view, whichever side it went to.
TEST(RemovedView, BoxesAmbiguousClustersInViolet) {
  if (!test::haveDisplay()) GTEST_SKIP() << "needs an X display: run under xvfb-run";
  const auto pair = test::tinyPair();
  dor::PipelineResult result;
  result.a.labels.assign(pair.a.size(), static_cast<std::uint8_t>(dor::PointLabel::Static));
  result.a.cluster.assign(pair.a.size(), -1);
  result.b.labels.assign(pair.b.size(), static_cast<std::uint8_t>(dor::PointLabel::Static));
  result.b.cluster.assign(pair.b.size(), -1);
  dor::Cluster kept;
  kept.id = 0;
  kept.indices = {4, 5, 7};
  kept.min = Eigen::Vector3f(4, 0.5f, 2);
  kept.max = Eigen::Vector3f(7, 1.5f, 3.5f);
  result.clusters.push_back(kept);
  ViewStyle style;
  style.legend = false;  // its swatch has the colour too
  style.title = false;
  CameraState camera;
  camera.position = {5.5, -12, 3};
  camera.focal = {5.5, 1, 2.75};
  const auto violet = [&] {
    return test::pixelsOf(renderView(ViewKind::Removed, {&pair, &result}, style, camera, 400, 300),
                          colours::kAmbiguous);
  };
  EXPECT_EQ(violet(), 0);
  result.clusters[0].ambiguous = true;
  EXPECT_GT(violet(), 50);
}
