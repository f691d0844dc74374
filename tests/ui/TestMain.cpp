// A GoogleTest main that owns the QApplication (and, for DOR_TEST_SCREEN, its X server). Listing tests (ctest
// discovery at build time) creates none, so it needs no display. Without a DISPLAY the GL tests skip
// themselves and the application uses Qt's offscreen platform.
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QDir>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <cstdlib>
#include <memory>

#include "dor/ui/PrivateDisplay.hpp"

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
#ifdef DOR_TEST_PLATFORM
  qputenv("QT_QPA_PLATFORM", DOR_TEST_PLATFORM);
#endif
  // DOR_TEST_SCREEN=WxH: a private Xvfb with a screen of that size, whatever display there is
  // (the layout tests); without Xvfb the tests that need it skip.
  std::unique_ptr<dor::ui::PrivateDisplay> screen;
  const QStringList size = qEnvironmentVariable("DOR_TEST_SCREEN").split('x');
  if (size.size() == 2 && !dor::ui::findOnPath("Xvfb").empty())
    screen = dor::ui::PrivateDisplay::start(size[0].toInt(), size[1].toInt());
  else if (size.size() == 2)
    qputenv("QT_QPA_PLATFORM", "offscreen");
  const char* display = std::getenv("DISPLAY");
  if ((!display || !*display) && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  // Settings go to a private folder, not the user's.
  QTemporaryDir config;
  qputenv("XDG_CONFIG_HOME", config.path().toUtf8());
  QSurfaceFormat format = QVTKOpenGLNativeWidget::defaultFormat();
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QApplication::setOrganizationName("DOR-test");
  QApplication::setApplicationName("dor-gui-test");
  const int result = RUN_ALL_TESTS();
  // Animations that Qt starts on its own (a line edit's clear button fading in) delete themselves
  // when they end: let them, so that LeakSanitizer finds only what the tests leave behind.
  QTest::qWait(250);
  return result;
}
