// The GUI's background runner under ThreadSanitizer: tests/ui/LiveRunnerTest.cpp and the bursts
// below, driven from a QCoreApplication (no display, no widgets: the runner needs only an event
// loop on the thread that owns it).
#include <gtest/gtest.h>

#include <QCoreApplication>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  QCoreApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
