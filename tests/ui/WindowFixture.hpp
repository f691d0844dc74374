#pragma once

#include <QString>
#include <QTest>
#include <memory>

#include "TestUtil.hpp"
#include "dor/ui/HandDecisionModel.hpp"
#include "dor/ui/MainWindow.hpp"

namespace dor::ui::test {

// A main window as the window tests use it: 1400×900, shown and exposed, its errors signalled
// rather than shown in dialogs. Null when it was never exposed.
inline std::unique_ptr<MainWindow> openTestWindow() {
  auto window = std::make_unique<MainWindow>();
  window->setErrorDialogsEnabled(false);
  window->resize(1400, 900);
  window->show();
  if (!QTest::qWaitForWindowExposed(window.get())) return nullptr;
  return window;
}

// Closes `window` once it is idle. With `unsavedDir`, its hand decisions are saved there first,
// so that closing asks nothing.
inline void closeTestWindow(std::unique_ptr<MainWindow>& window, const QString& unsavedDir = {}) {
  if (!window) return;
  waitUntil([&] { return !window->busy(); });
  if (!unsavedDir.isEmpty()) window->handDecisions()->saveUnsaved(unsavedDir);
  window->close();
  window.reset();
}

}  // namespace dor::ui::test
