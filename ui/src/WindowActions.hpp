#pragma once

#include <QList>
#include <vector>

#include "dor/ui/ColourMaps.hpp"

class QAction;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QMenu;
class QToolBar;

namespace dor::ui {

class MainWindow;

// The window's actions, menus and tool bars. Every action has its shortcut on the window, so
// that it works wherever the focus is, and lists itself in the F1 overlay.
struct WindowActions {
  explicit WindowActions(MainWindow& window);

  QAction* link = nullptr;
  QAction* next = nullptr;
  QAction* previous = nullptr;
  QAction* flip = nullptr;
  QAction* saveDecisions = nullptr;
  std::vector<QAction*> colourModes;  // by ColourMode value
  QMenu* recent = nullptr;
  QMenu* presets = nullptr;
  QMenu* panels = nullptr;
  QComboBox* colourCombo = nullptr;
  QDoubleSpinBox* rangeLo = nullptr;
  QDoubleSpinBox* rangeHi = nullptr;
  QCheckBox* rangeAuto = nullptr;
  QDoubleSpinBox* pointSize = nullptr;
  QList<QToolBar*> toolBars;

  // Colour modes that need ground truth are offered only with it.
  void setTruthAvailable(bool available);
  void showColourMode(ColourMode mode);
};

}  // namespace dor::ui
