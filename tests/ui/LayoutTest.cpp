// The window on a screen of a given size (DOR_TEST_SCREEN=WxH: TestMain starts an Xvfb of that
// size, without a window manager), with fresh settings: it fits the screen, every view stays
// usable, the selected cluster's reason is in view. With DOR_UI_TEST_SNAPSHOTS=DIR it saves the
// screen for a person.
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QGuiApplication>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QScreen>
#include <QSettings>
#include <QSignalSpy>
#include <QTableView>
#include <QTemporaryDir>
#include <set>

#include "TestUtil.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/ui/ClusterDetails.hpp"
#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/InputPanel.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/ScreenFit.hpp"
#include "dor/ui/SettingsKeys.hpp"
#include "dor/ui/Viewport.hpp"

using namespace dor::ui;

namespace {

QSize screenSize() {
  const QStringList parts = qEnvironmentVariable("DOR_TEST_SCREEN", "1366x768").split('x');
  return {parts.value(0).toInt(), parts.value(1).toInt()};
}

const QString kSequence = QString(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";

void snapshot(const char* name) {
  const QString dir = qEnvironmentVariable("DOR_UI_TEST_SNAPSHOTS");
  if (dir.isEmpty()) return;
  QCoreApplication::processEvents();
  const QSize s = screenSize();
  QGuiApplication::primaryScreen()->grabWindow(0).save(
      QString("%1/%2-%3x%4.png").arg(dir).arg(name).arg(s.width()).arg(s.height()));
}

// The KITTI pair when the real data is there (its warnings and long reasons are the test),
// else the demo scene.
bool openPair(MainWindow& window) {
  QSignalSpy shown(&window, &MainWindow::resultShown);
  if (QFileInfo::exists(kSequence + "/velodyne/000000.bin"))
    window.openSequence(kSequence, 0);
  else
    window.openDemo();
  return test::waitUntil([&] { return shown.count() > 0 && !window.busy(); }, 300000);
}

bool haveScreen() {
  return QGuiApplication::primaryScreen() && QGuiApplication::primaryScreen()->size() == screenSize();
}

}  // namespace

TEST(Layout, FreshSettingsFitTheScreenAndKeepEveryViewUsable) {
  if (!haveScreen()) GTEST_SKIP() << "no private Xvfb of the size asked for (is Xvfb installed?)";
  MainWindow window;
  window.setErrorDialogsEnabled(false);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(openPair(window));
  QTest::qWait(200);
  const QRect screen = QGuiApplication::primaryScreen()->geometry();
  EXPECT_TRUE(screen.contains(window.frameGeometry()))
      << "window " << window.frameGeometry().width() << "x" << window.frameGeometry().height() << " at "
      << window.frameGeometry().x() << "," << window.frameGeometry().y();
  for (const ViewKind kind : {ViewKind::A, ViewKind::B, ViewKind::Clusters, ViewKind::Removed}) {
    const QSize size = window.viewport(kind)->size();
    EXPECT_GE(size.width(), kMinimumViewSize.width()) << viewTitle(kind);
    EXPECT_GE(size.height(), kMinimumViewSize.height()) << viewTitle(kind);
    // The view lies inside the window: nothing cut off by the screen's edge.
    const QRect onScreen(window.viewport(kind)->mapToGlobal(QPoint(0, 0)), size);
    EXPECT_TRUE(screen.contains(onScreen)) << viewTitle(kind);
  }
  // Every panel is reachable: shown, or a tab.
  for (const char* name : {"parametersDock", "clustersDock", "inputDock"})
    EXPECT_FALSE(window.dock(name)->isHidden()) << name;
  snapshot("window");
  // The input panel holds every warning in full, and the alignment choice.
  window.dock("inputDock")->raise();
  QTest::qWait(100);
  for (const QString& w : window.warnings())
    EXPECT_FALSE(window.inputPanel()->warningList()->findItems(w, Qt::MatchStartsWith).isEmpty())
        << w.toStdString();
  EXPECT_TRUE(window.inputPanel()->alignBox()->isVisible());
  // Each frame's sampling, as the run estimated it, drawn on the screen in full.
  auto* sampling = window.inputPanel()->findChild<QLabel*>("samplingInfo");
  ASSERT_NE(sampling, nullptr);
  EXPECT_TRUE(sampling->text().startsWith("A: azimuth ")) << sampling->text().toStdString();
  EXPECT_TRUE(sampling->text().contains("\nB: azimuth ")) << sampling->text().toStdString();
  EXPECT_EQ(sampling->visibleRegion(), QRegion(sampling->rect()));
  const QRect onScreen(sampling->mapToGlobal(QPoint(0, 0)), sampling->size());
  EXPECT_TRUE(QGuiApplication::primaryScreen()->geometry().contains(onScreen));
  const QImage drawn = QGuiApplication::primaryScreen()->grabWindow(0).toImage().copy(onScreen);
  std::set<QRgb> colours;
  for (int y = 0; y < drawn.height(); ++y)
    for (int x = 0; x < drawn.width(); ++x) colours.insert(drawn.pixel(x, y));
  EXPECT_GT(colours.size(), 2u) << "no text drawn where the sampling label lies";
  snapshot("input");
  window.close();
}

TEST(Layout, AGeometrySavedOnALargerScreenIsNotReused) {
  if (!haveScreen()) GTEST_SKIP() << "no private Xvfb of the size asked for (is Xvfb installed?)";
  {
    QSettings s(settings::kOrganisation, settings::kApplication);
    s.setValue(settings::kWindowRect, QRect(0, 0, 3000, 2000));
    s.setValue(settings::kWindowMaximised, false);
  }
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  EXPECT_TRUE(QGuiApplication::primaryScreen()->geometry().contains(window.frameGeometry()));
  window.close();
  // A geometry that fits is kept.
  const QRect fits(20, 20, 1200, 680);
  {
    QSettings s(settings::kOrganisation, settings::kApplication);
    s.setValue(settings::kWindowRect, fits);
  }
  MainWindow again;
  EXPECT_EQ(again.geometry(), fits);
  QSettings(settings::kOrganisation, settings::kApplication).clear();
}

TEST(Layout, TheSelectedClustersReasonIsInViewWithoutScrolling) {
  if (!haveScreen()) GTEST_SKIP() << "no private Xvfb of the size asked for (is Xvfb installed?)";
  QSettings(settings::kOrganisation, settings::kApplication).clear();
  MainWindow window;
  window.setErrorDialogsEnabled(false);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(openPair(window));
  const dor::Cluster* target = nullptr;
  for (const auto& c : window.result()->clusters)
    if (c.frame == 0 && c.dynamic) target = &c;
  ASSERT_NE(target, nullptr);
  window.selectCluster(target->id);
  QTest::qWait(100);
  ASSERT_TRUE(test::waitUntil([&] { return window.clusterPanel()->rowCount() > 0; }, 5000));
  window.clusterPanel()->selectCluster(target->id, false);
  QTest::qWait(100);

  // The details pane: the decision and its reason, in view.
  QLabel* reason = window.clusterPanel()->details()->headingLabel();
  EXPECT_TRUE(reason->isVisible());
  EXPECT_TRUE(reason->text().contains(QString::fromStdString(target->reason).toHtmlEscaped()))
      << reason->text().toStdString();
  EXPECT_FALSE(reason->visibleRegion().isEmpty());
  const QRect inWindow(reason->mapTo(&window, QPoint(0, 0)), reason->size());
  EXPECT_TRUE(window.rect().contains(inWindow));
  // The reason column comes right after the id, inside the table's viewport.
  QTableView* table = window.clusterPanel()->table();
  const int column = window.clusterPanel()->columnOf("reason");
  ASSERT_EQ(column, 1);
  EXPECT_EQ(table->horizontalHeader()->visualIndex(column), 1);
  EXPECT_LE(table->columnViewportPosition(column) + 60, table->viewport()->width());
  snapshot("selected");
  window.close();
}
