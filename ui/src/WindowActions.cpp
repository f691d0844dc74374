#include "WindowActions.hpp"

#include <QAction>
#include <QActionGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QIcon>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QToolBar>
#include <QUndoStack>

#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/DatasetInputs.hpp"
#include "dor/ui/DemoScene.hpp"
#include "dor/ui/Dialogs.hpp"
#include "dor/ui/HelpOverlay.hpp"
#include "dor/ui/MainWindow.hpp"
#include "dor/ui/PairLoader.hpp"
#include "dor/ui/ParamPanel.hpp"
#include "dor/ui/ViewController.hpp"

namespace dor::ui {
namespace {

QIcon icon(const char* name) {
  return QIcon(QString(":/icons/%1.svg").arg(name));
}

}  // namespace

WindowActions::WindowActions(MainWindow& w) {
  auto action = [&w](const QString& text, const QList<QKeySequence>& keys, auto&& slot,
                     const QString& tip = {}, const char* iconName = nullptr) {
    auto* a = new QAction(text, &w);
    a->setShortcuts(keys);
    a->setToolTip(tip.isEmpty() ? text : tip);
    a->setStatusTip(a->toolTip());
    a->setShortcutContext(Qt::WindowShortcut);
    if (iconName) a->setIcon(icon(iconName));
    QObject::connect(a, &QAction::triggered, &w, slot);
    w.addAction(a);
    return a;
  };

  // File
  QMenu* file = w.menuBar()->addMenu("&File");
  auto* openPair = action(
      "&Open pair...", {QKeySequence::Open},
      [&w] {
        const QStringList files = dialogs::askPair(&w, w.dataFolder_);
        if (!files.isEmpty()) w.handleFiles(files);
      },
      "Open two point clouds (A then B): .bin, .pcd or .ply", "open-pair");
  auto* openSequence = action(
      "Open &sequence folder...", {QKeySequence("Ctrl+Shift+O")},
      [&w] {
        const QString dir = dialogs::askSequence(&w, w.dataFolder_);
        if (!dir.isEmpty()) w.openSequence(dir);
      },
      "Open a KITTI-style sequence folder (velodyne/, poses.txt, calib.txt, labels/)", "open-sequence");
  auto* openBag = action(
      "Open ROS &bag...", {QKeySequence("Ctrl+B")},
      [&w] {
        const QString file = dialogs::askBag(&w, w.dataFolder_);
        if (!file.isEmpty()) w.askBagTopics(file);
      },
      "Open a ROS 1 bag: choose its sensor_msgs/PointCloud2 topic and its poses, then step through its "
      "scans",
      "open-bag");
  openBag->setEnabled(bagsSupported());
  if (!bagsSupported()) openBag->setToolTip("This dor-gui was built without ROS bag support");
  auto* demo = action(
      "Open &demo scene", {QKeySequence("Ctrl+D")}, [&w] { w.openDemo(); },
      "The built-in generated street scene", "demo");
  demo->setEnabled(demoAvailable());
  file->addAction(openPair);
  file->addAction(openSequence);
  file->addAction(openBag);
  file->addAction(demo);
  recent = file->addMenu("Open &recent");
  file->addAction(action(
      "Load &ground truth...", {},
      [&w] {
        const QString a =
            dialogs::askLabels(&w, "Ground truth of frame A (SemanticKITTI .label)", w.dataFolder_);
        if (a.isEmpty()) return;
        const QString b = dialogs::askLabels(&w, "Ground truth of frame B (cancel: none)", w.dataFolder_);
        w.openInputs(w.inputSpec(), a, b);
      },
      "Colour by truth and score the result live: SemanticKITTI .label files for A and B"));
  file->addSeparator();
  file->addAction(action(
      "&Load parameters...", {QKeySequence("Ctrl+L")},
      [&w] {
        const QString path = dialogs::askOpenJson(&w, "Load parameters", w.outputFolder_);
        if (!path.isEmpty()) w.loadPreset(path);
      },
      "Load a parameter file (JSON, as dor --params reads)"));
  file->addAction(action(
      "&Save parameters...", {QKeySequence::Save},
      [&w] {
        const QString path = dialogs::askSaveFile(&w, "Save parameters", w.outputFolder_ + "/params.json",
                                                  "Parameters (*.json)", "json");
        if (!path.isEmpty()) w.savePreset(path);
      },
      "Save the parameters (JSON, as dor --params reads)"));
  presets = file->addMenu("&Presets");
  presets->setToolTipsVisible(true);
  file->addSeparator();
  saveDecisions = action(
      "Save &hand decisions...", {QKeySequence("Ctrl+Shift+S")},
      [&w] {
        const QString path =
            dialogs::askSaveFile(&w, "Save hand decisions", w.outputFolder_ + "/overrides.json",
                                 "Hand decisions (*.json)", "json");
        if (!path.isEmpty()) w.saveHandDecisions(path);
      },
      "Save this pair's hand decisions as JSON (dor run --overrides FILE reads it)");
  file->addAction(saveDecisions);
  file->addAction(action(
      "Load hand &decisions...", {},
      [&w] {
        const QString path = dialogs::askOpenJson(&w, "Load hand decisions", w.outputFolder_);
        if (!path.isEmpty()) w.loadHandDecisions(path);
      },
      "Apply hand decisions saved before (undoable)"));
  file->addSeparator();
  auto* exportResults = action(
      "&Export results...", {QKeySequence("Ctrl+E")},
      [&w] {
        const QString dir = dialogs::askExportFolder(&w, w.outputFolder_ + "/dor-out");
        if (!dir.isEmpty()) w.exportOutputs(dir);
      },
      "Write static_a.pcd, dynamic_a.pcd, labels, report.json (as dor run does) and overrides.json",
      "export");
  auto* screenshot = action(
      "Save screens&hot...", {QKeySequence("Ctrl+P")},
      [&w] {
        if (const auto choice = dialogs::askScreenshot(&w, w.outputFolder_))
          w.saveScreenshot(choice->path, choice->view, choice->size);
      },
      "Save one view or the whole grid as PNG at any size", "screenshot");
  file->addAction(exportResults);
  file->addAction(screenshot);
  file->addSeparator();
  file->addAction(action("&Quit", {QKeySequence::Quit}, [&w] { w.close(); }));

  // Edit
  QMenu* edit = w.menuBar()->addMenu("&Edit");
  QAction* undo = w.undo_->createUndoAction(&w, "&Undo");
  undo->setShortcuts(QKeySequence::Undo);
  QAction* redo = w.undo_->createRedoAction(&w, "&Redo");
  redo->setShortcuts({QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")});
  w.addAction(undo);
  w.addAction(redo);
  edit->addAction(undo);
  edit->addAction(redo);
  flip = action(
      "&Flip the selected cluster's decision", {QKeySequence("Ctrl+T")},
      [&w] {
        if (w.selectedCluster() >= 0) w.flipCluster(w.selectedCluster());
      },
      "Keep a removed cluster or remove a kept one (undoable)", "flip");
  edit->addAction(flip);
  edit->addAction(
      action("Clear the selection", {QKeySequence(Qt::Key_Escape)}, [&w] { w.selectCluster(-1); }));
  edit->addSeparator();
  edit->addAction(action("Find a parameter", {QKeySequence::Find}, [&w] {
    if (auto* dock = w.dock("parametersDock")) {
      dock->show();
      dock->raise();
    }
    w.params_->filterBox()->setFocus();
    w.params_->filterBox()->selectAll();
  }));
  edit->addAction(action("Reset parameters to defaults", {}, [&w] { w.setParams(dor::PipelineParams{}); }));

  // View
  QMenu* view = w.menuBar()->addMenu("&View");
  auto* home = action(
      "&Reset view", {QKeySequence("R")}, [&w] { w.applyCameraPreset(CameraPreset::Home); },
      "From above and behind the sensor, looking forward (R)", "view-home");
  auto* top = action(
      "&Top view", {QKeySequence("T")}, [&w] { w.applyCameraPreset(CameraPreset::Top); },
      "Straight down, +-40 m around the sensor (T)", "view-top");
  auto* side = action(
      "&Side view", {QKeySequence("S")}, [&w] { w.applyCameraPreset(CameraPreset::Side); },
      "From the left of the sensor (S)", "view-side");
  auto* front = action(
      "&Front view", {QKeySequence("F")}, [&w] { w.applyCameraPreset(CameraPreset::Front); },
      "From behind the sensor, looking forward along +x (F)", "view-front");
  link = action(
      "&Link cameras", {QKeySequence("L")}, [&w](bool on) { w.setCamerasLinked(on); },
      "Move the four cameras together (L)", "link");
  link->setCheckable(true);
  link->setChecked(true);
  for (auto* a : {home, top, side, front, link}) view->addAction(a);
  view->addSeparator();
  auto* modes = new QActionGroup(&w);
  colourModes.resize(kColourModeCount);
  for (int k = 0; k < kColourModeCount; ++k) {
    const auto mode = static_cast<ColourMode>(k);
    auto* a = action(QString("Colour by %1").arg(colourModeName(mode)),
                     {QKeySequence(QString::number(k + 1))}, [&w, mode] { w.setColourMode(mode); });
    a->setCheckable(true);
    a->setChecked(k == 0);
    a->setData(k);
    modes->addAction(a);
    view->addAction(a);
    colourModes[static_cast<std::size_t>(k)] = a;
  }
  view->addSeparator();
  view->addAction(action("Larger points", {QKeySequence("+"), QKeySequence("=")},
                         [&w] { w.setPointSize(w.pointSize() + 1); }));
  view->addAction(action("Smaller points", {QKeySequence("-")}, [&w] { w.setPointSize(w.pointSize() - 1); }));
  view->addSeparator();
  panels = view->addMenu("&Panels");
  view->addAction(action(
      "Hide or show the &panels", {QKeySequence("F9")},
      [&w] {
        bool anyShown = false;
        for (auto* dock : w.findChildren<QDockWidget*>()) anyShown |= dock->isVisible();
        for (auto* dock : w.findChildren<QDockWidget*>()) dock->setVisible(!anyShown);
      },
      "The views take the whole window (F9 brings the panels back)"));
  auto* help = action(
      "&Keyboard shortcuts", {QKeySequence(Qt::Key_F1), QKeySequence("?")}, [&w] { w.help_->toggle(); },
      "Every shortcut (F1)", "help");
  view->addAction(help);

  // Sequence
  QMenu* seq = w.menuBar()->addMenu("&Sequence");
  next = action(
      "&Next pair", {QKeySequence(Qt::Key_PageDown), QKeySequence("N")}, [&w] { w.nextPair(); },
      "The next pair of the sequence (PgDown, N)", "next");
  previous = action(
      "&Previous pair", {QKeySequence(Qt::Key_PageUp), QKeySequence("Shift+N")}, [&w] { w.previousPair(); },
      "The previous pair of the sequence (PgUp, Shift+N)", "previous");
  seq->addAction(next);
  seq->addAction(previous);

  // Tool bars
  QToolBar* files = w.addToolBar("Files");
  files->setObjectName("filesToolBar");
  files->addAction(openPair);
  files->addAction(openSequence);
  files->addAction(openBag);
  files->addAction(demo);
  files->addSeparator();
  files->addAction(previous);
  files->addAction(next);
  files->addWidget(new QLabel(" gap ", &w));
  w.gapSpin_ = new QSpinBox(&w);
  w.gapSpin_->setObjectName("gapBox");
  w.gapSpin_->setRange(1, 1);
  w.gapSpin_->setKeyboardTracking(false);
  w.gapSpin_->setToolTip("Frames between A and B; at most the sequence allows");
  QObject::connect(w.gapSpin_, qOverload<int>(&QSpinBox::valueChanged), &w,
                   [&w](int g) { w.setSequenceGap(g); });
  files->addWidget(w.gapSpin_);
  w.sequenceLabel_ = new QLabel(&w);
  files->addWidget(w.sequenceLabel_);
  files->addSeparator();
  files->addAction(exportResults);
  files->addAction(screenshot);
  files->addAction(flip);
  files->addAction(help);

  w.addToolBarBreak();
  QToolBar* bar = w.addToolBar("View");
  bar->setObjectName("viewToolBar");
  bar->addWidget(new QLabel("Colour A/B: ", &w));
  colourCombo = new QComboBox(&w);
  colourCombo->setObjectName("colourBox");
  for (int k = 0; k < kColourModeCount; ++k)
    colourCombo->addItem(colourModeName(static_cast<ColourMode>(k)), k);
  colourCombo->setToolTip("How the Cloud A and Cloud B views colour points (keys 1-6)");
  QObject::connect(colourCombo, qOverload<int>(&QComboBox::activated), &w, [this, &w](int i) {
    w.setColourMode(static_cast<ColourMode>(colourCombo->itemData(i).toInt()));
  });
  bar->addWidget(colourCombo);
  bar->addWidget(new QLabel(" range ", &w));
  rangeLo = new QDoubleSpinBox(&w);
  rangeHi = new QDoubleSpinBox(&w);
  for (auto* s : {rangeLo, rangeHi}) {
    s->setRange(-1000, 100000);
    s->setDecimals(2);
    s->setSingleStep(0.1);
    s->setKeyboardTracking(false);
    s->setToolTip("The value range the colour map spans");
    bar->addWidget(s);
    QObject::connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), &w, [this, &w] {
      w.setColourRange(w.colourMode(), {rangeLo->value(), rangeHi->value(), false});
    });
  }
  rangeAuto = new QCheckBox("auto", &w);
  rangeAuto->setToolTip("2nd to 98th percentile of frame A");
  QObject::connect(rangeAuto, &QCheckBox::toggled, &w, [this, &w](bool on) {
    w.setColourRange(w.colourMode(), {rangeLo->value(), rangeHi->value(), on});
  });
  bar->addWidget(rangeAuto);
  bar->addSeparator();
  bar->addWidget(new QLabel("point size ", &w));
  pointSize = new QDoubleSpinBox(&w);
  pointSize->setRange(1, 10);
  pointSize->setDecimals(0);
  pointSize->setToolTip("Point size in pixels (+ / -)");
  QObject::connect(pointSize, qOverload<double>(&QDoubleSpinBox::valueChanged), &w,
                   [&w](double v) { w.setPointSize(v); });
  bar->addWidget(pointSize);
  bar->addSeparator();
  for (auto* a : {home, top, side, front, link}) bar->addAction(a);
  toolBars = {files, bar};
  for (auto* t : toolBars) t->setIconSize({20, 20});
  setTruthAvailable(false);
}

void WindowActions::setTruthAvailable(bool available) {
  for (const auto mode : {ColourMode::Truth, ColourMode::Outcome}) {
    const int k = static_cast<int>(mode);
    colourModes[static_cast<std::size_t>(k)]->setEnabled(available);
    if (auto* model = qobject_cast<QStandardItemModel*>(colourCombo->model()))
      model->item(k)->setEnabled(available);
  }
}

void WindowActions::showColourMode(ColourMode mode) {
  const int k = static_cast<int>(mode);
  colourModes[static_cast<std::size_t>(k)]->setChecked(true);
  if (colourCombo->currentIndex() != k) colourCombo->setCurrentIndex(k);
}

}  // namespace dor::ui
