#include "dor/ui/MainWindow.hpp"

#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QFutureWatcher>
#include <QGridLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QUrl>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Report.hpp"
#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/DemoScene.hpp"
#include "dor/ui/HelpOverlay.hpp"
#include "dor/ui/LiveRunner.hpp"
#include "dor/ui/OffscreenRenderer.hpp"
#include "dor/ui/ParamPanel.hpp"
#include "dor/ui/SettingsKeys.hpp"
#include "dor/ui/Viewport.hpp"

namespace dor::ui {
namespace {

// An undo step made of two closures.
class LambdaCommand : public QUndoCommand {
 public:
  LambdaCommand(const QString& text, std::function<void()> redo, std::function<void()> undo)
      : QUndoCommand(text), redo_(std::move(redo)), undo_(std::move(undo)) {}
  void redo() override { redo_(); }
  void undo() override { undo_(); }

 private:
  std::function<void()> redo_, undo_;
};

struct LoadOutcome {
  std::shared_ptr<dor::FramePair> pair;
  std::optional<dor::KittiSequence> sequence;
  QString error;
};

std::size_t hashIndices(const std::vector<int>& indices) {
  std::size_t h = 1469598103934665603ull;
  for (int i : indices) h = (h ^ static_cast<std::size_t>(i)) * 1099511628211ull;
  return h;
}

bool isCloudFile(const QString& path) {
  const QString s = QFileInfo(path).suffix().toLower();
  return s == "bin" || s == "pcd" || s == "ply";
}

QString fmt(double v, int decimals = 2) {
  return QString::number(v, 'f', decimals);
}

}  // namespace

bool MainWindow::ClusterKey::operator<(const ClusterKey& o) const {
  return std::tie(frame, size, hash) < std::tie(o.frame, o.size, o.hash);
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), undo_(new QUndoStack(this)) {
  setWindowTitle("dor-gui");
  setObjectName("dorMainWindow");
  setAcceptDrops(true);
  qRegisterMetaType<dor::ui::PointRef>("dor::ui::PointRef");

  auto* central = new QWidget(this);
  auto* grid = new QGridLayout(central);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->setSpacing(2);
  link_ = std::make_unique<CameraLink>([this](const std::vector<int>& which) { scheduleRender(which); });
  for (int i = 0; i < kViewCount; ++i) {
    const ViewKind kind = kGridOrder[static_cast<std::size_t>(i)];
    auto* view = new Viewport(kind, central);
    view->setObjectName(QString("view-") + viewFileName(kind));
    views_[static_cast<std::size_t>(kind)] = view;
    grid->addWidget(view, i / 2, i % 2);
    connect(view, &Viewport::pointPicked, this, [this](const PointRef& p) { showPointInfo(p); });
  }
  // Link in ViewKind order so that index == static_cast<int>(kind).
  for (const auto* view : views_) link_->add(view->renderer());
  setCentralWidget(central);

  runner_ = new LiveRunner(this);
  connect(runner_, &LiveRunner::finished, this, [this](const RunOutput& out) { onRunFinished(out); });
  connect(runner_, &LiveRunner::failed, this, [this](const QString& message) { showError(message); });
  connect(runner_, &LiveRunner::stageChanged, this,
          [this](const QString& stage) { stageLabel_->setText("running: " + stage); });
  connect(runner_, &LiveRunner::busyChanged, this, [this](bool busy) {
    busyBar_->setVisible(busy || loading_);
    stageLabel_->setVisible(busy);
  });

  buildDocks();
  buildActions();
  help_ = new HelpOverlay(central);
  help_->setActions(findChildren<QAction*>());

  busyBar_ = new QProgressBar(this);
  busyBar_->setRange(0, 0);
  busyBar_->setMaximumWidth(110);
  busyBar_->setMaximumHeight(14);
  busyBar_->setToolTip("The pipeline is running");
  busyBar_->hide();
  stageLabel_ = new QLabel(this);
  stageLabel_->hide();
  timesLabel_ = new QLabel(this);
  timesLabel_->setToolTip("Per-stage times of the last run (ms); * marks the stages it recomputed");
  // Warnings stay in view while they hold: a bad B-to-A transform is the first cause of false
  // removals, and a message that times out is easily missed.
  warningLabel_ = new QLabel(this);
  warningLabel_->setObjectName("warningLabel");
  warningLabel_->setStyleSheet("QLabel { color: #c05000; font-weight: bold; }");
  warningLabel_->hide();
  statusBar()->addPermanentWidget(warningLabel_);
  statusBar()->addPermanentWidget(stageLabel_);
  statusBar()->addPermanentWidget(busyBar_);
  statusBar()->addPermanentWidget(timesLabel_);

  connect(this, &MainWindow::filesDropped, this, &MainWindow::handleFiles);
  restoreSettings();
}

MainWindow::~MainWindow() {
  // The views' renderers go before the link that observes their cameras.
  link_.reset();
}

// ---------------------------------------------------------------------------------------------
// Building

void MainWindow::buildDocks() {
  params_ = new ParamPanel(this);
  connect(params_, &ParamPanel::paramChanged, this, [this] { paramChanged(); });
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(params_);
  scroll->setWidgetResizable(true);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* paramDock = new QDockWidget("Parameters", this);
  paramDock->setObjectName("parametersDock");
  paramDock->setWidget(scroll);
  scroll->setMinimumWidth(330);
  addDockWidget(Qt::LeftDockWidgetArea, paramDock);

  clusters_ = new ClusterPanel(this);
  connect(clusters_, &ClusterPanel::clusterSelected, this, [this](int id) { selectCluster(id); });
  connect(clusters_, &ClusterPanel::flipRequested, this, [this](int id) { flipCluster(id); });
  auto* clusterDock = new QDockWidget("Clusters", this);
  clusterDock->setObjectName("clustersDock");
  clusterDock->setWidget(clusters_);
  clusters_->setMinimumWidth(340);
  addDockWidget(Qt::RightDockWidgetArea, clusterDock);
}

void MainWindow::buildActions() {
  auto action = [this](const QString& text, const QList<QKeySequence>& keys, auto&& slot,
                       const QString& tip = {}) {
    auto* a = new QAction(text, this);
    a->setShortcuts(keys);
    a->setToolTip(tip.isEmpty() ? text : tip);
    a->setShortcutContext(Qt::WindowShortcut);
    connect(a, &QAction::triggered, this, slot);
    addAction(a);
    return a;
  };

  // File
  QMenu* file = menuBar()->addMenu("&File");
  auto* openPairA = action(
      "&Open pair...", {QKeySequence::Open}, [this] { openPairDialog(); },
      "Open two point clouds (A then B): .bin, .pcd or .ply");
  auto* openSeqA = action(
      "Open &sequence folder...", {QKeySequence("Ctrl+Shift+O")}, [this] { openSequenceDialog(); },
      "Open a KITTI-style sequence folder (velodyne/, poses.txt, calib.txt)");
  auto* demoA = action(
      "Open &demo scene", {QKeySequence("Ctrl+D")}, [this] { openDemo(); },
      "The built-in generated street scene");
  demoA->setEnabled(demoAvailable());
  file->addAction(openPairA);
  file->addAction(openSeqA);
  file->addAction(demoA);
  recentMenu_ = file->addMenu("Open &recent");
  file->addSeparator();
  file->addAction(action(
      "&Load parameters...", {QKeySequence("Ctrl+L")}, [this] { loadPresetDialog(); },
      "Load a parameter preset (JSON, as dor --params reads)"));
  file->addAction(action(
      "&Save parameters...", {QKeySequence::Save}, [this] { savePresetDialog(); },
      "Save the parameters as a preset (JSON, as dor --params reads)"));
  file->addAction(action("Reset parameters to defaults", {}, [this] { setParams(dor::PipelineParams{}); }));
  file->addSeparator();
  auto* exportA = action(
      "&Export results...", {QKeySequence("Ctrl+E")}, [this] { exportDialog(); },
      "Write static_a.pcd, dynamic_a.pcd, labels and report.json as dor run does");
  auto* shotA = action(
      "Save screens&hot...", {QKeySequence("Ctrl+P")}, [this] { screenshotDialog(); },
      "Save one view or the whole grid as PNG at a chosen size");
  file->addAction(exportA);
  file->addAction(shotA);
  file->addSeparator();
  file->addAction(action("&Quit", {QKeySequence::Quit}, [this] { close(); }));

  // Edit
  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undo_->createUndoAction(this, "&Undo");
  undo->setShortcuts(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this, "&Redo");
  redo->setShortcuts({QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")});
  addAction(undo);
  addAction(redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addAction(action("&Flip the selected cluster's decision", {QKeySequence("Ctrl+T")}, [this] {
    if (highlight_ >= 0) flipCluster(highlight_);
  }));
  edit->addAction(
      action("Clear the selection", {QKeySequence(Qt::Key_Escape)}, [this] { selectCluster(-1); }));

  // View
  QMenu* view = menuBar()->addMenu("&View");
  auto* resetA = action(
      "&Reset view", {QKeySequence("R")}, [this] { applyCameraPreset(CameraPreset::Home); },
      "From above and behind the sensor, looking forward");
  auto* topA = action(
      "&Top view", {QKeySequence("T")}, [this] { applyCameraPreset(CameraPreset::Top); },
      "Straight down, +-40 m around the sensor");
  auto* sideA = action(
      "&Side view", {QKeySequence("S")}, [this] { applyCameraPreset(CameraPreset::Side); },
      "From the left of the sensor");
  auto* frontA = action(
      "&Front view", {QKeySequence("F")}, [this] { applyCameraPreset(CameraPreset::Front); },
      "From behind the sensor, looking forward along +x");
  linkAction_ = action(
      "&Link cameras", {QKeySequence("L")}, [this](bool on) { setCamerasLinked(on); },
      "Move the four cameras together");
  linkAction_->setCheckable(true);
  linkAction_->setChecked(true);
  for (auto* a : {resetA, topA, sideA, frontA, linkAction_}) view->addAction(a);
  view->addSeparator();
  auto* modes = new QActionGroup(this);
  const std::array<ColourMode, 4> modeList = {ColourMode::Height, ColourMode::Intensity, ColourMode::Label,
                                              ColourMode::Cluster};
  for (std::size_t k = 0; k < modeList.size(); ++k) {
    const ColourMode mode = modeList[k];
    auto* a = action(QString("Colour by %1").arg(colourModeName(mode)),
                     {QKeySequence(QString::number(k + 1))}, [this, mode] { setColourMode(mode); });
    a->setCheckable(true);
    a->setChecked(k == 0);
    a->setData(static_cast<int>(mode));
    modes->addAction(a);
    view->addAction(a);
  }
  view->addSeparator();
  view->addAction(action("Larger points", {QKeySequence("+"), QKeySequence("=")},
                         [this] { setPointSize(style_.pointSize + 1); }));
  view->addAction(
      action("Smaller points", {QKeySequence("-")}, [this] { setPointSize(style_.pointSize - 1); }));
  view->addSeparator();
  auto* helpA = action("&Keyboard shortcuts", {QKeySequence(Qt::Key_F1), QKeySequence("?")},
                       [this] { help_->toggle(); });
  view->addAction(helpA);

  // Sequence
  QMenu* seq = menuBar()->addMenu("&Sequence");
  nextAction_ =
      action("&Next pair", {QKeySequence(Qt::Key_PageDown), QKeySequence("N")}, [this] { nextPair(); });
  previousAction_ = action("&Previous pair", {QKeySequence(Qt::Key_PageUp), QKeySequence("Shift+N")},
                           [this] { previousPair(); });
  seq->addAction(nextAction_);
  seq->addAction(previousAction_);
  nextAction_->setEnabled(false);
  previousAction_->setEnabled(false);

  // Tool bars
  QToolBar* files = addToolBar("Files");
  files->setObjectName("filesToolBar");
  files->addAction(openPairA);
  files->addAction(openSeqA);
  files->addAction(demoA);
  files->addSeparator();
  files->addAction(previousAction_);
  files->addAction(nextAction_);
  files->addWidget(new QLabel(" gap ", this));
  gapSpin_ = new QSpinBox(this);
  gapSpin_->setRange(1, 50);
  gapSpin_->setToolTip("Frames between A and B in a sequence");
  connect(gapSpin_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int g) { setSequenceGap(g); });
  files->addWidget(gapSpin_);
  sequenceLabel_ = new QLabel(this);
  files->addWidget(sequenceLabel_);
  files->addSeparator();
  files->addAction(exportA);
  files->addAction(shotA);
  files->addAction(helpA);

  addToolBarBreak();
  QToolBar* bar = addToolBar("View");
  bar->setObjectName("viewToolBar");
  bar->addWidget(new QLabel("Colour A/B: ", this));
  colourCombo_ = new QComboBox(this);
  for (auto mode : modeList) colourCombo_->addItem(colourModeName(mode), static_cast<int>(mode));
  colourCombo_->setToolTip("How the Cloud A and Cloud B views colour points (keys 1-4)");
  connect(colourCombo_, qOverload<int>(&QComboBox::activated), this,
          [this](int i) { setColourMode(static_cast<ColourMode>(colourCombo_->itemData(i).toInt())); });
  bar->addWidget(colourCombo_);
  bar->addWidget(new QLabel(" range ", this));
  rangeLo_ = new QDoubleSpinBox(this);
  rangeHi_ = new QDoubleSpinBox(this);
  for (auto* s : {rangeLo_, rangeHi_}) {
    s->setRange(-1000, 100000);
    s->setDecimals(2);
    s->setSingleStep(0.1);
    s->setKeyboardTracking(false);
    s->setToolTip("The value range the colour map spans");
    bar->addWidget(s);
    connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
      setColourRange(style_.mode, {rangeLo_->value(), rangeHi_->value(), false});
    });
  }
  rangeAuto_ = new QCheckBox("auto", this);
  rangeAuto_->setToolTip("2nd to 98th percentile of frame A");
  connect(rangeAuto_, &QCheckBox::toggled, this, [this](bool on) {
    if (on)
      setColourRange(style_.mode, {0, 1, true});
    else
      setColourRange(style_.mode, {rangeLo_->value(), rangeHi_->value(), false});
  });
  bar->addWidget(rangeAuto_);
  bar->addSeparator();
  bar->addWidget(new QLabel("point size ", this));
  pointSizeSpin_ = new QDoubleSpinBox(this);
  pointSizeSpin_->setRange(1, 10);
  pointSizeSpin_->setDecimals(0);
  pointSizeSpin_->setValue(style_.pointSize);
  pointSizeSpin_->setToolTip("Point size in pixels (+ / -)");
  connect(pointSizeSpin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { setPointSize(v); });
  bar->addWidget(pointSizeSpin_);
  bar->addSeparator();
  for (auto* a : {resetA, topA, sideA, frontA, linkAction_}) bar->addAction(a);
  updateRangeControls();
}

// ---------------------------------------------------------------------------------------------
// Inputs

void MainWindow::loadAsync(
    const QString& description, const RecentFiles::Entry& entry,
    std::function<std::shared_ptr<dor::FramePair>(std::optional<dor::KittiSequence>&)> load, bool keepCamera,
    std::size_t sequenceIndex) {
  const std::uint64_t serial = ++loadSerial_;
  loading_ = true;
  busyBar_->show();
  statusBar()->showMessage("loading " + description + " ...");
  auto* watcher = new QFutureWatcher<LoadOutcome>(this);
  connect(watcher, &QFutureWatcher<LoadOutcome>::finished, this,
          [this, watcher, serial, description, entry, keepCamera, sequenceIndex] {
            watcher->deleteLater();
            if (serial != loadSerial_) return;  // a newer load replaced this one
            loading_ = false;
            busyBar_->setVisible(runner_->busy());
            LoadOutcome outcome = watcher->result();
            if (!outcome.error.isEmpty()) {
              showError(outcome.error);
              return;
            }
            if (!entry.isEmpty()) {
              recent_.add(entry);
              rebuildRecentMenu();
            }
            sequence_ = std::move(outcome.sequence);
            sequenceIndex_ = sequenceIndex;
            if (!keepCamera) cameraPlaced_ = false;
            setPair(outcome.pair, description);
          });
  watcher->setFuture(QtConcurrent::run([load = std::move(load)] {
    LoadOutcome outcome;
    try {
      outcome.pair = load(outcome.sequence);
    } catch (const std::exception& e) {
      outcome.error = QString::fromStdString(e.what());
    }
    return outcome;
  }));
}

void MainWindow::openDemo() {
  loadAsync(
      "the demo scene", {},
      [](std::optional<dor::KittiSequence>&) { return std::make_shared<dor::FramePair>(makeDemoPair()); },
      false);
}

void MainWindow::openPair(const QString& a, const QString& b) {
  dor::InputSpec spec;
  spec.a = a.toStdString();
  spec.b = b.toStdString();
  lastFolder_ = QFileInfo(a).absolutePath();
  loadAsync(
      QFileInfo(a).fileName() + " + " + QFileInfo(b).fileName(), {a, b},
      [spec](std::optional<dor::KittiSequence>&) {
        return std::make_shared<dor::FramePair>(dor::loadFramePair(spec));
      },
      false);
}

void MainWindow::openSequence(const QString& dir, int indexA) {
  lastFolder_ = QFileInfo(dir).absolutePath();
  openSequenceAt(dir, static_cast<std::size_t>(std::max(indexA, 0)), false);
}

void MainWindow::openSequenceAt(const QString& dir, std::size_t indexA, bool keepCamera) {
  dor::InputSpec spec;
  spec.kitti = dir.toStdString();
  spec.index_a = indexA;
  spec.index_b = indexA + static_cast<std::size_t>(gap_);
  const QString description =
      QString("%1 pair %2 %3").arg(QFileInfo(dir).fileName()).arg(spec.index_a).arg(spec.index_b);
  loadAsync(
      description, keepCamera ? RecentFiles::Entry{} : RecentFiles::Entry{dir},
      [spec](std::optional<dor::KittiSequence>& sequence) {
        sequence = dor::openKittiSequence(spec.kitti);
        if (spec.index_b >= sequence->size())
          throw std::runtime_error(spec.kitti + ": pair " + std::to_string(spec.index_a) + " " +
                                   std::to_string(spec.index_b) + " is beyond the " +
                                   std::to_string(sequence->size()) + " scans");
        return std::make_shared<dor::FramePair>(dor::loadFramePair(spec));
      },
      keepCamera, indexA);
}

void MainWindow::openInputs(const dor::InputSpec& spec) {
  if (!spec.kitti.empty()) {
    gap_ = static_cast<int>(
        std::max<std::size_t>(spec.index_b > spec.index_a ? spec.index_b - spec.index_a : 1, 1));
    gapSpin_->blockSignals(true);
    gapSpin_->setValue(gap_);
    gapSpin_->blockSignals(false);
    openSequence(QString::fromStdString(spec.kitti), static_cast<int>(spec.index_a));
    return;
  }
  const bool plain = !spec.sensor_origin && spec.pose_b_to_a.empty();
  if (plain) {
    openPair(QString::fromStdString(spec.a), QString::fromStdString(spec.b));
    return;
  }
  loadAsync(
      QString::fromStdString(spec.a + " + " + spec.b), {},
      [spec](std::optional<dor::KittiSequence>&) {
        return std::make_shared<dor::FramePair>(dor::loadFramePair(spec));
      },
      false);
}

void MainWindow::setPair(std::shared_ptr<const dor::FramePair> pair, const QString& description) {
  pair_ = std::move(pair);
  description_ = description;
  base_.reset();
  shown_.reset();
  recomputed_.clear();
  stages_.clear();
  overrides_.clear();
  undo_->clear();
  highlight_ = -1;
  highlightKey_.reset();
  clusters_->setClusters(nlohmann::json::array(), {}, -1);
  autoRanges_ = autoRanges(*pair_);
  setWindowTitle("dor-gui - " + description);
  updateRangeControls();
  updateSequenceLabel();
  updateStageTimes();
  if (!cameraPlaced_) {
    applyCameraPreset(CameraPreset::Home);
    cameraPlaced_ = true;
  }
  updateViews();
  note(QString("opened %1: A %2 points, B %3 points")
           .arg(description)
           .arg(pair_->a.size())
           .arg(pair_->b.size()));
  runner_->setPair(pair_, params());
  emit pairLoaded();
}

void MainWindow::nextPair() {
  if (!sequence_) return;
  if (sequenceIndex_ + 1 + static_cast<std::size_t>(gap_) >= sequence_->size()) return;
  openSequenceAt(QString::fromStdString(sequence_->dir), sequenceIndex_ + 1, true);
}

void MainWindow::previousPair() {
  if (!sequence_ || sequenceIndex_ == 0) return;
  openSequenceAt(QString::fromStdString(sequence_->dir), sequenceIndex_ - 1, true);
}

void MainWindow::setSequenceGap(int gap) {
  if (gap < 1 || gap == gap_) return;
  gap_ = gap;
  if (gapSpin_->value() != gap) {
    const QSignalBlocker block(gapSpin_);
    gapSpin_->setValue(gap);
  }
  if (!sequence_) return;
  const std::size_t index =
      std::min(sequenceIndex_, sequence_->size() > static_cast<std::size_t>(gap) + 1
                                   ? sequence_->size() - 1 - static_cast<std::size_t>(gap)
                                   : 0);
  openSequenceAt(QString::fromStdString(sequence_->dir), index, true);
}

void MainWindow::updateSequenceLabel() {
  if (!sequence_) {
    sequenceLabel_->setText("");
    nextAction_->setEnabled(false);
    previousAction_->setEnabled(false);
    return;
  }
  const std::size_t a = sequenceIndex_, b = sequenceIndex_ + static_cast<std::size_t>(gap_);
  QString text = QString(" pair %1 - %2 of %3 scans").arg(a).arg(b).arg(sequence_->size());
  if (b < sequence_->times.size())
    text += QString(" (%1 s apart)").arg(fmt(sequence_->times[b] - sequence_->times[a]));
  sequenceLabel_->setText(text + " ");
  nextAction_->setEnabled(b + 1 < sequence_->size());
  previousAction_->setEnabled(a > 0);
}

void MainWindow::handleFiles(const QStringList& paths) {
  if (paths.isEmpty()) return;
  if (paths.size() == 1 && QFileInfo(paths.front()).isDir()) {
    openSequence(paths.front());
    return;
  }
  if (paths.size() == 1 && QFileInfo(paths.front()).suffix().toLower() == "json") {
    loadPreset(paths.front());
    return;
  }
  if (paths.size() == 2 && isCloudFile(paths[0]) && isCloudFile(paths[1])) {
    QStringList sorted = paths;
    // Dropped files come in no particular order; by name, A comes first (000000.bin, 000001.bin).
    if (QFileInfo(sorted[0]).absolutePath() == QFileInfo(sorted[1]).absolutePath()) sorted.sort();
    openPair(sorted[0], sorted[1]);
    return;
  }
  if (paths.size() == 1 && isCloudFile(paths.front())) {
    showError("Open two point clouds, A and B, together (got only " + QFileInfo(paths.front()).fileName() +
              ")");
    return;
  }
  showError("Cannot open " + paths.join(", ") +
            ": drop two point clouds (.bin, .pcd, .ply), a sequence folder or a parameter file (.json)");
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  event->acceptProposedAction();
  emit filesDropped(paths);
}

// ---------------------------------------------------------------------------------------------
// Parameters and runs

const dor::PipelineParams& MainWindow::params() const {
  return params_->params();
}

void MainWindow::setParams(const dor::PipelineParams& p) {
  params_->setParams(p);
  if (pair_) runner_->runNow(p);
}

void MainWindow::paramChanged() {
  const auto problems = params().validate();
  params_->showProblems(problems);
  if (!problems.empty()) {
    note("not run: " + QString::fromStdString(problems.front()));
    return;
  }
  if (pair_) runner_->request(params());
}

bool MainWindow::loadPreset(const QString& path) {
  try {
    const auto p = dor::loadParamsFile(path.toStdString());
    lastFolder_ = QFileInfo(path).absolutePath();
    setParams(p);
    note("loaded parameters from " + path);
    return true;
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::savePreset(const QString& path) {
  try {
    const std::string text = dor::toJson(params()).dump(2) + "\n";
    dor::writeFileAtomically(path.toStdString(), [&](std::ostream& out) { out << text; });
    note("saved parameters to " + path);
    return true;
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::busy() const {
  return loading_ || runner_->busy();
}

void MainWindow::onRunFinished(const RunOutput& output) {
  base_ = output.result;
  recomputed_ = output.recomputed;
  stages_ = base_->stages;
  // Hand decisions survive a re-run when their cluster is still there, point for point.
  int dropped = 0;
  for (auto it = overrides_.begin(); it != overrides_.end();) {
    if (idOf(it->first) < 0) {
      it = overrides_.erase(it);
      ++dropped;
    } else {
      ++it;
    }
  }
  if (dropped) note(QString("%1 hand decision(s) dropped: their clusters changed").arg(dropped));
  highlight_ = highlightKey_ ? idOf(*highlightKey_) : -1;
  if (highlight_ < 0) highlightKey_.reset();
  updateWarnings();
  rebuildShown();
  updateStageTimes();
  updateViews();
  emit resultShown();
}

void MainWindow::rebuildShown() {
  if (!base_) return;
  auto shown = std::make_shared<dor::PipelineResult>(*base_);
  // A cluster's own hand decision wins over the one its shadow owner passes on: owners first.
  for (const bool parts : {false, true})
    for (const auto& [key, dynamic] : overrides_) {
      const int id = idOf(key);
      if (id < 0) continue;
      const auto c = std::find_if(shown->clusters.begin(), shown->clusters.end(),
                                  [&](const dor::Cluster& k) { return k.id == id; });
      if ((c->part_of >= 0) == parts) dor::overrideClusterDecision(*shown, id, dynamic);
    }
  shown_ = shown;
  // The table follows right after the views: the views come first for live tuning.
  if (tableScheduled_) return;
  tableScheduled_ = true;
  QTimer::singleShot(0, this, [this] {
    tableScheduled_ = false;
    refreshClusterTable();
  });
}

void MainWindow::refreshClusterTable() {
  if (!shown_ || !pair_) return;
  std::set<int> manual;
  for (const auto& entry : overrides_) {
    const int id = idOf(entry.first);
    if (id >= 0) manual.insert(id);
  }
  const auto report = dor::makeReport(*pair_, *shown_, params());
  clusters_->setClusters(report.at("clusters"), manual, highlight_);
}

std::optional<MainWindow::ClusterKey> MainWindow::keyOf(int clusterId) const {
  if (!base_) return std::nullopt;
  for (const auto& c : base_->clusters)
    if (c.id == clusterId) return ClusterKey{c.frame, c.indices.size(), hashIndices(c.indices)};
  return std::nullopt;
}

int MainWindow::idOf(const ClusterKey& key) const {
  if (!base_) return -1;
  for (const auto& c : base_->clusters)
    if (c.frame == key.frame && c.indices.size() == key.size && hashIndices(c.indices) == key.hash)
      return c.id;
  return -1;
}

void MainWindow::flipCluster(int id) {
  if (!shown_) return;
  const auto key = keyOf(id);
  if (!key) return;
  bool dynamic = false;
  for (const auto& c : shown_->clusters)
    if (c.id == id) dynamic = c.dynamic;
  const auto it = overrides_.find(*key);
  const std::optional<bool> before = it == overrides_.end() ? std::nullopt : std::optional<bool>(it->second);
  const bool after = !dynamic;
  const ClusterKey k = *key;
  undo_->push(new LambdaCommand(
      QString("%1 cluster %2").arg(after ? "remove" : "keep").arg(id),
      [this, k, after] { setOverride(k, after); }, [this, k, before] { setOverride(k, before); }));
}

void MainWindow::setOverride(const ClusterKey& key, std::optional<bool> dynamic) {
  if (dynamic)
    overrides_[key] = *dynamic;
  else
    overrides_.erase(key);
  rebuildShown();
  updateViews();
  const int id = idOf(key);
  note(QString("cluster %1 %2")
           .arg(id)
           .arg(!dynamic ? "back to the pipeline's decision"
                         : (*dynamic ? "removed by hand" : "kept by hand")));
}

void MainWindow::selectCluster(int id) {
  if (id == highlight_) return;
  highlight_ = id;
  highlightKey_ = id >= 0 ? keyOf(id) : std::nullopt;
  clusters_->selectCluster(id, false);
  if (shown_ && id >= 0) {
    for (const auto& c : shown_->clusters) {
      if (c.id != id) continue;
      const Vec3 centre = {c.centroid.x(), c.centroid.y(), c.centroid.z()};
      if (link_->linked()) {
        centredOn(cameraState(ViewKind::A), centre).apply(views_[0]->renderer()->GetActiveCamera());
      } else {
        for (auto* v : views_)
          centredOn(CameraState::capture(v->renderer()->GetActiveCamera()), centre)
              .apply(v->renderer()->GetActiveCamera());
      }
    }
  }
  updateViews();
}

// ---------------------------------------------------------------------------------------------
// Views

SceneData MainWindow::sceneData() const {
  return {pair_.get(), shown_.get()};
}

ViewStyle MainWindow::styleFor(ViewKind kind) const {
  ViewStyle s = style_;
  s.heightRange = heightOverride_.value_or(autoRanges_.height);
  s.intensityRange = intensityOverride_.value_or(autoRanges_.intensity);
  s.highlightCluster = highlight_;
  s.fontSize = fontSizeFor(static_cast<int>(views_[static_cast<std::size_t>(kind)]->height() *
                                            views_[static_cast<std::size_t>(kind)]->devicePixelRatioF()));
  return s;
}

void MainWindow::refreshViews() {
  updateViews();
}

void MainWindow::updateViews() {
  if (!pair_) return;
  const auto start = std::chrono::steady_clock::now();
  const SceneData data = sceneData();
  std::vector<int> changed;
  for (auto* v : views_)
    if (v->scene().update(data, styleFor(v->kind()))) changed.push_back(static_cast<int>(v->kind()));
  const auto built = std::chrono::steady_clock::now();
  lastSceneMs_ = std::chrono::duration<double, std::milli>(built - start).count();
  renderViews(changed);
  lastRenderMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - built).count();
}

void MainWindow::renderViews(const std::vector<int>& which) {
  for (int i : which) views_[static_cast<std::size_t>(i)]->render();
}

void MainWindow::scheduleRender(const std::vector<int>& which) {
  renderQueue_.insert(renderQueue_.end(), which.begin(), which.end());
  if (renderScheduled_) return;
  renderScheduled_ = true;
  QTimer::singleShot(0, this, [this] {
    renderScheduled_ = false;
    auto queue = std::move(renderQueue_);
    renderQueue_.clear();
    std::sort(queue.begin(), queue.end());
    queue.erase(std::unique(queue.begin(), queue.end()), queue.end());
    renderViews(queue);
  });
}

Vec3 MainWindow::sensorOrigin() const {
  if (!pair_) return {0, 0, 0};
  const auto& o = pair_->a.sensor_origin;
  return {o.x(), o.y(), o.z()};
}

void MainWindow::applyCameraPreset(CameraPreset preset) {
  const CameraState state = presetCamera(preset, sensorOrigin());
  if (link_->linked()) {
    state.apply(views_[0]->renderer()->GetActiveCamera(), true);
  } else {
    for (auto* v : views_) state.apply(v->renderer()->GetActiveCamera(), true);
  }
  scheduleRender({0, 1, 2, 3});
}

void MainWindow::setCamerasLinked(bool linked) {
  link_->setLinked(linked);
  if (linkAction_->isChecked() != linked) linkAction_->setChecked(linked);
  if (linked) link_->sync(0);
  note(linked ? "cameras linked" : "cameras move separately");
}

bool MainWindow::camerasLinked() const {
  return link_->linked();
}

CameraState MainWindow::cameraState(ViewKind view) const {
  return CameraState::capture(views_[static_cast<std::size_t>(view)]->renderer()->GetActiveCamera());
}

void MainWindow::setColourMode(ColourMode mode) {
  style_.mode = mode;
  const int index = colourCombo_->findData(static_cast<int>(mode));
  if (index >= 0 && colourCombo_->currentIndex() != index) colourCombo_->setCurrentIndex(index);
  for (auto* a : findChildren<QAction*>())
    if (a->isCheckable() && a->data().isValid() && a->actionGroup())
      a->setChecked(a->data().toInt() == static_cast<int>(mode));
  updateRangeControls();
  updateViews();
}

void MainWindow::setPointSize(double size) {
  size = std::clamp(size, 1.0, 10.0);
  style_.pointSize = size;
  if (pointSizeSpin_->value() != size) {
    const QSignalBlocker block(pointSizeSpin_);
    pointSizeSpin_->setValue(size);
  }
  updateViews();
}

void MainWindow::setColourRange(ColourMode mode, const ValueRange& range) {
  std::optional<ValueRange> value;
  if (!range.automatic && range.hi > range.lo) value = range;
  if (!range.automatic && range.hi <= range.lo) {
    note("colour range: the upper end must be above the lower one");
    return;
  }
  if (mode == ColourMode::Height)
    heightOverride_ = value;
  else if (mode == ColourMode::Intensity)
    intensityOverride_ = value;
  updateRangeControls();
  updateViews();
}

void MainWindow::updateRangeControls() {
  const bool continuous = style_.mode == ColourMode::Height || style_.mode == ColourMode::Intensity;
  const ValueRange r = style_.mode == ColourMode::Height ? heightOverride_.value_or(autoRanges_.height)
                                                         : intensityOverride_.value_or(autoRanges_.intensity);
  const bool automatic = style_.mode == ColourMode::Height ? !heightOverride_ : !intensityOverride_;
  for (auto* s : {rangeLo_, rangeHi_}) {
    s->setEnabled(continuous);
    s->setSuffix(style_.mode == ColourMode::Height ? " m" : "");
  }
  rangeAuto_->setEnabled(continuous);
  const QSignalBlocker b1(rangeLo_), b2(rangeHi_), b3(rangeAuto_);
  rangeLo_->setValue(r.lo);
  rangeHi_->setValue(r.hi);
  rangeAuto_->setChecked(automatic);
}

void MainWindow::showPointInfo(const PointRef& ref) {
  if (!pair_ || ref.index < 0) return;
  const auto i = static_cast<std::size_t>(ref.index);
  const dor::Frame& frame = ref.frame == 0 ? pair_->a : pair_->b;
  if (i >= frame.size()) return;
  const auto& p = (*frame.cloud)[i];
  QString text = QString("%1 point #%2: x %3, y %4, z %5 m; intensity %6")
                     .arg(ref.frame == 0 ? "A" : "B")
                     .arg(ref.index)
                     .arg(fmt(p.x))
                     .arg(fmt(p.y))
                     .arg(fmt(p.z))
                     .arg(fmt(p.intensity, 3));
  if (ref.frame == 1 && shown_ && shown_->b_in_a && i < shown_->b_in_a->size()) {
    const auto& q = (*shown_->b_in_a)[i];
    text += QString(" (in A's frame: %1, %2, %3)").arg(fmt(q.x)).arg(fmt(q.y)).arg(fmt(q.z));
  }
  if (shown_) {
    const dor::FrameLabels& labels = ref.frame == 0 ? shown_->a : shown_->b;
    const int cluster = labels.cluster[i];
    text += QString("; label %1; cluster %2")
                .arg(dor::labelName(static_cast<dor::PointLabel>(labels.labels[i])))
                .arg(cluster < 0 ? QString("none") : QString::number(cluster));
  }
  pointInfo_ = text;
  clusters_->setPointInfo(text);
  statusBar()->showMessage(text, 10000);
  emit pointPicked(text);
}

QString MainWindow::stageTimesText() const {
  if (stages_.empty()) return {};
  QStringList parts;
  double total = 0;
  for (const auto& s : stages_) {
    const bool redone = std::find(recomputed_.begin(), recomputed_.end(), s.name) != recomputed_.end();
    parts << QString("%1%2 %3").arg(QString::fromStdString(s.name), redone ? "*" : "", fmt(s.ms, 1));
    if (redone) total += s.ms;
  }
  return parts.join("  ") + QString("  ms; this run %1 ms").arg(fmt(total, 1));
}

void MainWindow::updateStageTimes() {
  timesLabel_->setText(stageTimesText());
}

// ---------------------------------------------------------------------------------------------
// Exports

bool MainWindow::exportOutputs(const QString& dir) {
  if (!pair_ || !shown_) {
    showError("Nothing to export yet: open a pair and wait for the pipeline");
    return false;
  }
  try {
    dor::writeRunOutputs(dir.toStdString(), *pair_, *shown_, params());
    lastFolder_ = dir;
    note("wrote static_a.pcd, dynamic_a.pcd, labels_a.bin, labels_b.bin, report.json to " + dir);
    return true;
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::saveScreenshot(const QString& path, int view, QSize size) {
  if (!pair_) {
    showError("Nothing to save yet: open a pair first");
    return false;
  }
  try {
    const SceneData data = sceneData();
    Image image;
    if (view >= 0 && view < kViewCount) {
      const auto kind = static_cast<ViewKind>(view);
      image = renderView(kind, data, styleFor(kind), cameraState(kind), size.width(), size.height());
    } else {
      std::array<ViewStyle, kViewCount> styles;
      std::array<CameraState, kViewCount> cameras;
      for (std::size_t k = 0; k < kGridOrder.size(); ++k) {
        styles[k] = styleFor(kGridOrder[k]);
        cameras[k] = cameraState(kGridOrder[k]);
      }
      image = renderGrid(data, styles, cameras, size.width(), size.height());
    }
    writePng(image, path.toStdString());
    note("saved " + path);
    return true;
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
}

// ---------------------------------------------------------------------------------------------
// Dialogs

void MainWindow::openPairDialog() {
  const QString filter = "Point clouds (*.bin *.pcd *.ply);;All files (*)";
  QStringList files = QFileDialog::getOpenFileNames(this, "Open frames A and B", lastFolder_, filter);
  if (files.size() == 1) {
    const QString b =
        QFileDialog::getOpenFileName(this, "Open frame B", QFileInfo(files[0]).absolutePath(), filter);
    if (b.isEmpty()) return;
    files << b;
    openPair(files[0], files[1]);
    return;
  }
  if (!files.isEmpty()) handleFiles(files);
}

void MainWindow::openSequenceDialog() {
  const QString dir =
      QFileDialog::getExistingDirectory(this, "Open a KITTI-style sequence folder", lastFolder_);
  if (!dir.isEmpty()) openSequence(dir);
}

void MainWindow::loadPresetDialog() {
  const QString path = QFileDialog::getOpenFileName(this, "Load parameters", lastFolder_,
                                                    "Parameters (*.json);;All files (*)");
  if (!path.isEmpty()) loadPreset(path);
}

void MainWindow::savePresetDialog() {
  QString path = QFileDialog::getSaveFileName(this, "Save parameters", lastFolder_ + "/params.json",
                                              "Parameters (*.json)");
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += ".json";
  savePreset(path);
}

void MainWindow::exportDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, "Export results to folder", lastFolder_);
  if (!dir.isEmpty()) exportOutputs(dir);
}

void MainWindow::screenshotDialog() {
  QDialog dialog(this);
  dialog.setWindowTitle("Save screenshot");
  auto* form = new QFormLayout(&dialog);
  auto* which = new QComboBox(&dialog);
  which->addItem("The whole grid", -1);
  for (auto kind : kGridOrder) which->addItem(viewTitle(kind), static_cast<int>(kind));
  auto* width = new QSpinBox(&dialog);
  auto* height = new QSpinBox(&dialog);
  QSettings settings(settings::kOrganisation, settings::kApplication);
  for (auto* s : {width, height}) s->setRange(64, 8192);
  width->setValue(settings.value(settings::kScreenshotWidth, 1920).toInt());
  height->setValue(settings.value(settings::kScreenshotHeight, 1080).toInt());
  form->addRow("View", which);
  form->addRow("Width (px)", width);
  form->addRow("Height (px)", height);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  settings.setValue(settings::kScreenshotWidth, width->value());
  settings.setValue(settings::kScreenshotHeight, height->value());
  const int view = which->currentData().toInt();
  const QString name = view < 0 ? "grid" : viewFileName(static_cast<ViewKind>(view));
  QString path = QFileDialog::getSaveFileName(this, "Save screenshot", lastFolder_ + "/" + name + ".png",
                                              "PNG images (*.png)");
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += ".png";
  saveScreenshot(path, view, {width->value(), height->value()});
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  for (const auto& entry : recent_.entries()) {
    auto* a = recentMenu_->addAction(RecentFiles::describe(entry));
    a->setToolTip(entry.join("\n"));
    connect(a, &QAction::triggered, this, [this, entry] { handleFiles(entry); });
  }
  recentMenu_->setEnabled(!recentMenu_->isEmpty());
}

// ---------------------------------------------------------------------------------------------
// Messages and settings

QStringList MainWindow::warnings() const {
  QStringList list;
  if (base_)
    for (const auto& w : base_->warnings) list << QString::fromStdString(w);
  return list;
}

void MainWindow::updateWarnings() {
  const QStringList list = warnings();
  for (const QString& w : list)
    if (!shownWarnings_.contains(w)) note("warning: " + w);
  shownWarnings_ = list;
  warningLabel_->setVisible(!list.isEmpty());
  warningLabel_->setText(list.size() == 1 ? "1 warning" : QString("%1 warnings").arg(list.size()));
  warningLabel_->setToolTip(list.join("\n"));
}

void MainWindow::note(const QString& message) {
  statusBar()->showMessage(message, 6000);
  emit statusMessage(message);
}

void MainWindow::showError(const QString& message) {
  statusBar()->showMessage("error: " + message, 15000);
  emit errorOccurred(message);
  if (!errorDialogs_) return;
  // Non-modal: the window stays usable and tests never block on it.
  if (!errorBox_) {
    errorBox_ = new QMessageBox(QMessageBox::Warning, "dor-gui", message, QMessageBox::Ok, this);
    errorBox_->setAttribute(Qt::WA_DeleteOnClose);
    errorBox_->setModal(false);
    errorBox_->setWindowModality(Qt::NonModal);
  } else {
    errorBox_->setText(message);
  }
  errorBox_->show();
  errorBox_->raise();
}

void MainWindow::saveSettings() {
  QSettings s(settings::kOrganisation, settings::kApplication);
  s.setValue(settings::kWindowGeometry, saveGeometry());
  s.setValue(settings::kWindowState, saveState());
  recent_.save(s, settings::kRecentFiles);
  s.setValue(settings::kLastFolder, lastFolder_);
  s.setValue(settings::kPointSize, style_.pointSize);
  s.setValue(settings::kColourMode, static_cast<int>(style_.mode));
  s.setValue(settings::kLinkCameras, link_->linked());
  s.setValue(settings::kSequenceGap, gap_);
}

void MainWindow::restoreSettings() {
  QSettings s(settings::kOrganisation, settings::kApplication);
  if (!restoreGeometry(s.value(settings::kWindowGeometry).toByteArray())) resize(1840, 1000);
  restoreState(s.value(settings::kWindowState).toByteArray());
  recent_.load(s, settings::kRecentFiles);
  rebuildRecentMenu();
  lastFolder_ = s.value(settings::kLastFolder).toString();
  style_.pointSize = std::clamp(s.value(settings::kPointSize, 2.0).toDouble(), 1.0, 10.0);
  {
    const QSignalBlocker block(pointSizeSpin_);
    pointSizeSpin_->setValue(style_.pointSize);
  }
  const int mode = s.value(settings::kColourMode, 0).toInt();
  if (mode >= 0 && mode <= 3) setColourMode(static_cast<ColourMode>(mode));
  setCamerasLinked(s.value(settings::kLinkCameras, true).toBool());
  gap_ = std::clamp(s.value(settings::kSequenceGap, 1).toInt(), 1, 50);
  const QSignalBlocker block(gapSpin_);
  gapSpin_->setValue(gap_);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  saveSettings();
  event->accept();
}

}  // namespace dor::ui
