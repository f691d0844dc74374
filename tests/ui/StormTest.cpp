// The window under a storm (issue #12): hundreds of slider moves while runs are in flight, pair
// steps, hand decisions, undo, resizes and bad inputs interleaved. Afterwards it must show what a
// fresh run of the final state gives (dor run's bytes, a fresh window's pixels), hold no more
// memory than before, and it must survive being closed in the middle of a run or a load.
#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <QFile>
#include <QFileInfo>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QThreadPool>
#include <QUndoStack>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "TestUtil.hpp"
#include "WindowFixture.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/HandDecisionModel.hpp"
#include "dor/ui/LiveRunner.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/ParamPanel.hpp"
#include "dor/ui/ViewController.hpp"

#ifdef DOR_HAVE_SIM
#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Sequence.hpp"
#endif

using namespace dor::ui;
namespace fs = std::filesystem;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // their allocators keep freed memory: RSS says nothing
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Resident memory of this process (bytes), without the freed memory malloc keeps for reuse
// (a burst leaves up to a sixth more of that, which is no growth).
double residentBytes() {
  malloc_trim(0);
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::string bytesOf(const QString& path) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The sliders the storm drags: each moves one stage's input, none can make another invalid.
const QStringList kSliders = {"outliers.stddev_mul",
                              "ground.distance_threshold",
                              "cluster.tolerance",
                              "change.visibility.match_tolerance",
                              "decision.evidence.vacated_share",
                              "decision.motion.moving_speed"};

class Storm : public testing::Test {
 protected:
  static void SetUpTestSuite() {
#ifdef DOR_HAVE_SIM
    dir_ = new QTemporaryDir;
    dor::sim::SceneConfig config;
    config.frames = 5;
    config.lidar.points_scale = 0.2;
    dor::sim::writeKittiSequence(dor::sim::generateSequence(config), sequence().toStdString());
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
    ASSERT_TRUE(shown(*window_, [&] { window_->openSequence(sequence(), 0); }));
  }
  void TearDown() override {
    test::closeTestWindow(window_, tmp_.path());
  }
  static QString sequence() {
    return dir_->filePath("seq");
  }
  // Waits for the next shown result after `change`, and for the window to be idle.
  static bool shown(MainWindow& window, const std::function<void()>& change) {
    QSignalSpy spy(&window, &MainWindow::resultShown);
    change();
    return test::waitUntil([&] { return spy.count() > 0 && !window.busy(); }, 300000);
  }
  // Waits for the error that `change` causes, and for the window to be idle.
  QString failure(const std::function<void()>& change) {
    QSignalSpy errors(window_.get(), &MainWindow::errorOccurred);
    change();
    if (!test::waitUntil([&] { return errors.count() > 0 && !window_->busy(); }, 120000)) return {};
    return errors.last()[0].toString();
  }
  void moveSlider(std::mt19937& rng) {
    QSlider* slider = window_->paramPanel()->slider(
        kSliders[std::uniform_int_distribution<int>(0, kSliders.size() - 1)(rng)]);
    // The middle half of the range: no run on the extremes takes minutes.
    const int quarter = (slider->maximum() - slider->minimum()) / 4;
    slider->setValue(
        std::uniform_int_distribution<int>(slider->minimum() + quarter, slider->maximum() - quarter)(rng));
  }
  void flipSomeCluster(std::mt19937& rng) {
    const auto result = window_->result();
    if (!result || result->clusters.empty()) return;
    const auto& c =
        result->clusters[std::uniform_int_distribution<std::size_t>(0, result->clusters.size() - 1)(rng)];
    if (c.part_of < 0) window_->flipCluster(c.id);
  }

  static QTemporaryDir* dir_;
  std::unique_ptr<MainWindow> window_;
  QTemporaryDir tmp_;
};
QTemporaryDir* Storm::dir_ = nullptr;

}  // namespace

TEST_F(Storm, FiveHundredChangesInFlightEndOnWhatAFreshRunShows) {
  QFile bad(tmp_.filePath("broken.pcd"));
  ASSERT_TRUE(bad.open(QIODevice::WriteOnly));
  bad.write("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\ngarbage\n");
  bad.close();
  std::mt19937 rng(12);
  // A first round, so that every cache and pool the window keeps is there before measuring.
  for (int i = 0; i < 20; ++i) moveSlider(rng);
  ASSERT_TRUE(test::waitUntil([&] { return !window_->busy(); }, 300000));
  const double before = residentBytes();

  const std::vector<QSize> sizes = {{1400, 900}, {900, 600}, {1900, 1050}, {1280, 720}};
  int changes = 0, steps = 0, flips = 0, undos = 0, resizes = 0, badOpens = 0;
  for (int i = 0; i < 500; ++i) {
    const int what = std::uniform_int_distribution<int>(0, 99)(rng);
    if (what < 80) {
      moveSlider(rng);
      ++changes;
    } else if (what < 86) {
      (what % 2 ? window_->nextPair() : window_->previousPair());
      ++steps;
    } else if (what < 92) {
      flipSomeCluster(rng);
      ++flips;
    } else if (what < 95) {
      window_->undoStack()->undo();
      ++undos;
    } else if (what < 98) {
      window_->resize(sizes[static_cast<std::size_t>(what) % sizes.size()]);
      ++resizes;
    } else {
      if (what % 2)
        emit window_->filesDropped({bad.fileName(), bad.fileName()});
      else
        window_->openSequence(tmp_.filePath("no-such-folder"));
      ++badOpens;
    }
    // Sometimes at once, sometimes with a run (or a load) under way.
    QTest::qWait(std::uniform_int_distribution<int>(0, 12)(rng));
  }
  ASSERT_TRUE(test::waitUntil([&] { return !window_->busy(); }, 300000)) << "still busy after the burst";
  QTest::qWait(300);  // nothing left in the queues either
  ASSERT_FALSE(window_->busy());
  const double after = residentBytes();
  std::cout << "storm: resident memory " << before / 1e6 << " MB before, " << after / 1e6 << " MB after\n";
  if (!kSanitized) {
    EXPECT_LE(after, 1.1 * before);
  }
  std::cout << "storm: " << changes << " slider moves, " << steps << " pair steps, " << flips << " flips, "
            << undos << " undos, " << resizes << " resizes, " << badOpens << " bad opens\n";

  // The pair shown is the one the loader last loaded, and the result is of that pair.
  const dor::InputSpec spec = window_->inputSpec();
  const auto pair = window_->pair();
  const auto result = window_->result();
  ASSERT_TRUE(pair && result);
  const auto scan = [&](std::size_t i) {
    return QString("%1/velodyne/%2.bin").arg(sequence()).arg(i, 6, 10, QChar('0')).toStdString();
  };
  EXPECT_EQ(pair->a.source, scan(spec.index_a));
  EXPECT_EQ(pair->b.source, scan(spec.index_b));
  EXPECT_EQ(result->a.labels.size(), pair->a.size());
  EXPECT_EQ(result->b.labels.size(), pair->b.size());

  // What it shows is what dor run gives for the final parameters and hand decisions.
  const QString gui = tmp_.filePath("gui"), params = tmp_.filePath("params.json");
  ASSERT_TRUE(window_->exportOutputs(gui));
  ASSERT_TRUE(window_->savePreset(params));
  const QString cli = tmp_.filePath("cli");
  const auto run =
      test::run(QString("%1 run --kitti %2 --pair %3 %4 --params %5 --overrides %6/overrides.json "
                        "--out %7")
                    .arg(DOR_BIN, sequence())
                    .arg(spec.index_a)
                    .arg(spec.index_b)
                    .arg(params, gui, cli)
                    .toStdString());
  ASSERT_EQ(run.code, 0) << run.output;
  for (const char* file : {"labels_a.bin", "labels_b.bin", "static_a.pcd", "dynamic_a.pcd"})
    EXPECT_EQ(bytesOf(gui + "/" + file), bytesOf(cli + "/" + file)) << file << " differs from dor run's";

  // And its views and cluster list are those of a fresh window given the same state.
  auto fresh = test::openTestWindow();
  ASSERT_TRUE(fresh);
  ASSERT_TRUE(shown(*fresh, [&] { fresh->openInputs(spec); }));
  ASSERT_TRUE(shown(*fresh, [&] { fresh->setParams(window_->params()); }));
  ASSERT_TRUE(fresh->loadHandDecisions(gui + "/overrides.json"));
  ASSERT_TRUE(test::waitUntil([&] { return !fresh->busy(); }));
  QTest::qWait(300);  // the cluster table follows the views an event later, as in the stormed window
  for (MainWindow* w : {window_.get(), fresh.get()})
    EXPECT_EQ(w->clusterPanel()->rowCount(), static_cast<int>(w->result()->clusters.size()))
        << "the cluster table does not list the clusters shown";
  EXPECT_EQ(fresh->clusterPanel()->rowCount(), window_->clusterPanel()->rowCount());
  for (MainWindow* w : {window_.get(), fresh.get()}) {
    w->selectCluster(-1);
    w->setColourMode(ColourMode::Label);
    w->applyCameraPreset(CameraPreset::Top);
  }
  const auto grid = [](MainWindow& w) { return w.views()->render(-1, QSize(1000, 750)); };
  const Image stormed = grid(*window_), expected = grid(*fresh);
  ASSERT_EQ(stormed.rgb.size(), expected.rgb.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < stormed.rgb.size(); ++i) differing += stormed.rgb[i] != expected.rgb[i];
  EXPECT_EQ(differing, 0u) << "the views differ from a fresh window's";
  fresh->handDecisions()->saveUnsaved(tmp_.path());
  fresh.reset();
}

TEST_F(Storm, BadInputsLeaveThePreviousPairShownAndTheWindowUsable) {
  const auto pair = window_->pair();
  const auto result = window_->result();
  const auto unchanged = [&] { return window_->pair() == pair && window_->result() == result; };

  QFile bad(tmp_.filePath("broken.pcd"));
  ASSERT_TRUE(bad.open(QIODevice::WriteOnly));
  bad.write(
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 9\nPOINTS 9\nDATA binary\n");
  bad.close();
  EXPECT_TRUE(failure([&] {
                emit window_->filesDropped({bad.fileName(), bad.fileName()});
              }).contains("broken.pcd"));
  EXPECT_TRUE(unchanged());
  const QString missing = tmp_.filePath("no-such-folder");
  EXPECT_TRUE(failure([&] { window_->openSequence(missing); }).contains(missing));
  EXPECT_TRUE(unchanged());
  // A bad open that replaces a step still loading: the step is given up, the pair stays.
  EXPECT_TRUE(failure([&] {
                window_->nextPair();
                window_->openSequence(missing);
              }).contains(missing));
  EXPECT_TRUE(unchanged());

  // Unreadable: a copy of the sequence whose scans nobody may read (root may read anything).
  const fs::path locked = tmp_.filePath("locked").toStdString();
  fs::copy(sequence().toStdString(), locked, fs::copy_options::recursive);
  fs::permissions(locked / "velodyne", fs::perms::none);
  if (geteuid() != 0) {
    EXPECT_TRUE(failure([&] {
                  window_->openSequence(QString::fromStdString(locked.string()));
                }).contains(QString::fromStdString(locked.string())));
    EXPECT_TRUE(unchanged());
  } else {
    std::cout << "running as root: the unreadable folder is readable, not tried\n";
  }
  fs::permissions(locked / "velodyne", fs::perms::owner_all);

  // Still tunable, on the same pair.
  ASSERT_TRUE(
      shown(*window_, [&] { window_->paramPanel()->setValue("decision.evidence.vacated_share", 0.6); }));
  EXPECT_EQ(window_->pair(), pair);
  EXPECT_NE(window_->result(), result);
  EXPECT_DOUBLE_EQ(window_->params().decision.evidence.vacated_share, 0.6);
}

TEST_F(Storm, ClosingInTheMiddleOfARunOrALoadEndsCleanly) {
  // A run in flight.
  window_->runner()->setDebounceMs(0);
  window_->paramPanel()->setValue("cluster.tolerance", 0.45);
  ASSERT_TRUE(window_->runner()->busy());
  window_->close();
  window_.reset();
  // A step loading, a run queued behind it.
  window_ = test::openTestWindow();
  ASSERT_TRUE(window_);
  ASSERT_TRUE(shown(*window_, [&] { window_->openSequence(sequence(), 0); }));
  window_->nextPair();
  window_->paramPanel()->setValue("cluster.tolerance", 0.55);
  ASSERT_TRUE(window_->busy());
  window_->close();
  window_.reset();
  // The very first load.
  window_ = test::openTestWindow();
  ASSERT_TRUE(window_);
  window_->openSequence(sequence(), 1);
  window_.reset();
  // Background loads finish into nothing; then a new window works as ever.
  ASSERT_TRUE(test::waitUntil([] { return QThreadPool::globalInstance()->activeThreadCount() == 0; }));
  QTest::qWait(100);
  window_ = test::openTestWindow();
  ASSERT_TRUE(window_);
  ASSERT_TRUE(shown(*window_, [&] { window_->openSequence(sequence(), 2); }));
  EXPECT_EQ(window_->result()->a.labels.size(), window_->pair()->a.size());
}
