// Where the window opens: inside the screen, whatever was saved.
#include <gtest/gtest.h>

#include "dor/ui/ScreenFit.hpp"

using namespace dor::ui;

TEST(ScreenFit, FreshSettingsOpenAtMostTheAvailableArea) {
  const QRect small(0, 0, 1366, 740);  // 1366x768 less a panel
  const QRect r = initialGeometry(std::nullopt, small, kPreferredWindowSize, {8, 34});
  EXPECT_TRUE(small.contains(r.adjusted(-4, -30, 4, 4)))
      << r.x() << "," << r.y() << " " << r.width() << "x" << r.height();
  EXPECT_EQ(r.width(), 1366 - 8);
  EXPECT_EQ(r.height(), 740 - 34);
  // A large screen: the preferred size, centred.
  const QRect large(0, 0, 2560, 1400);
  const QRect l = initialGeometry(std::nullopt, large);
  EXPECT_EQ(l.size(), kPreferredWindowSize);
  EXPECT_EQ(l.center(), large.center());
}

TEST(ScreenFit, ASavedGeometryIsRestoredOnlyWhenItFits) {
  const QRect screen(0, 0, 1366, 768);
  const QRect fits(100, 80, 1000, 600), tooLarge(0, 0, 1840, 1000), offScreen(2000, 0, 800, 600);
  EXPECT_EQ(initialGeometry(fits, screen), fits);
  EXPECT_TRUE(screen.contains(initialGeometry(tooLarge, screen)));
  EXPECT_TRUE(screen.contains(initialGeometry(offScreen, screen)));
  // A second screen to the right keeps its own coordinates.
  const QRect right(1920, 0, 1366, 768);
  EXPECT_TRUE(right.contains(initialGeometry(tooLarge, right)));
}

TEST(ScreenFit, SmallScreensAreCompact) {
  EXPECT_TRUE(isCompactScreen({0, 0, 1366, 768}));
  EXPECT_TRUE(isCompactScreen({0, 0, 1280, 720}));
  EXPECT_FALSE(isCompactScreen({0, 0, 1920, 1080}));
}
