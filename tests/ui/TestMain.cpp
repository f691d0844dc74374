// A GoogleTest main that owns the QApplication. Listing tests (ctest discovery at build time)
// creates none, so it needs no display. Without a DISPLAY the GL tests skip themselves and the
// application uses Qt's offscreen platform.
#include <gtest/gtest.h>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QDir>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <cstdlib>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
#ifdef DOR_TEST_PLATFORM
  qputenv("QT_QPA_PLATFORM", DOR_TEST_PLATFORM);
#endif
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
  return RUN_ALL_TESTS();
}
