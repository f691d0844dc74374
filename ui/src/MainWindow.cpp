#include "dor/ui/MainWindow.hpp"

#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTimer>
#include <QUndoStack>
#include <QUrl>
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "WindowActions.hpp"
#include "dor/core/HandDecisions.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Presets.hpp"
#include "dor/core/Report.hpp"
#include "dor/ui/ClusterDetails.hpp"
#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/DatasetInputs.hpp"
#include "dor/ui/Dialogs.hpp"
#include "dor/ui/HandDecisionModel.hpp"
#include "dor/ui/HelpOverlay.hpp"
#include "dor/ui/InputPanel.hpp"
#include "dor/ui/LiveRunner.hpp"
#include "dor/ui/OffscreenRenderer.hpp"
#include "dor/ui/PairLoader.hpp"
#include "dor/ui/ParamPanel.hpp"
#include "dor/ui/ParamsCommand.hpp"
#include "dor/ui/ScreenFit.hpp"
#include "dor/ui/SettingsKeys.hpp"
#include "dor/ui/ViewController.hpp"
#include "dor/ui/Viewport.hpp"

// The icons compiled into dor_ui (a static library) are registered by hand.
static void initDorResources() {
  Q_INIT_RESOURCE(dor);
}

namespace dor::ui {
namespace {

bool isCloudFile(const QString& path) {
  const QString s = QFileInfo(path).suffix().toLower();
  return s == "bin" || s == "pcd" || s == "ply";
}

bool isHandDecisionFile(const QString& path) {
  std::ifstream in(path.toStdString());
  try {
    const auto json = nlohmann::json::parse(in);
    return json.is_object() && json.contains("decisions") && json.contains("format");
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

QString fmt(double v, int decimals = 2) {
  return QString::number(v, 'f', decimals);
}

bool sameParams(const dor::PipelineParams& a, const dor::PipelineParams& b) {
  return dor::toJson(a) == dor::toJson(b);
}

const dor::Cluster* clusterById(const dor::PipelineResult& result, int id) {
  const auto it = std::find_if(result.clusters.begin(), result.clusters.end(),
                               [&](const dor::Cluster& c) { return c.id == id; });
  return it == result.clusters.end() ? nullptr : &*it;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), undo_(new QUndoStack(this)) {
  initDorResources();
  setWindowTitle("dor-gui");
  setWindowIcon(QIcon(":/icons/dor-gui.svg"));
  setObjectName("dorMainWindow");
  setAcceptDrops(true);
  qRegisterMetaType<dor::ui::PointRef>("dor::ui::PointRef");

  auto* central = new QWidget(this);
  auto* grid = new QGridLayout(central);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->setSpacing(2);
  views_ = new ViewController(central);
  for (int i = 0; i < kViewCount; ++i) {
    Viewport* view = views_->view(kGridOrder[static_cast<std::size_t>(i)]);
    view->setMinimumSize(kMinimumViewSize);
    grid->addWidget(view, i / 2, i % 2);
  }
  setCentralWidget(central);
  connect(views_, &ViewController::pointPicked, this, [this](const PointRef& p) { showPointInfo(p); });
  connect(views_, &ViewController::clickedEmpty, this, [this] { clearPointInfo(); });

  runner_ = new LiveRunner(this);
  loader_ = new PairLoader(this);
  decisions_ = new HandDecisionModel(this);
  connect(runner_, &LiveRunner::finished, this, [this](const RunOutput& out) { onRunFinished(out); });
  connect(runner_, &LiveRunner::failed, this, [this](const QString& message) { showError(message); });
  connect(loader_, &PairLoader::loaded, this, [this](const LoadedPair& loaded) { onLoaded(loaded); });
  connect(loader_, &PairLoader::failed, this, [this](const QString& message) {
    showError(message);
    updateSequenceControls();
  });
  connect(decisions_, &HandDecisionModel::shownChanged, this, [this] { onShownChanged(); });

  buildDocks();
  loadedAlign_ = dor::toJson(params()).at("align").dump();
  actions_ = std::make_unique<WindowActions>(*this);
  help_ = new HelpOverlay(central);
  help_->setActions(findChildren<QAction*>());
  buildStatusBar();
  // PgUp / PgDown step through the sequence wherever the focus is; a spin box keeps them
  // otherwise (and would step its own value, past the sequence's end).
  for (auto* box : findChildren<QAbstractSpinBox*>()) box->installEventFilter(this);

  connect(this, &MainWindow::filesDropped, this, &MainWindow::handleFiles);
  restoreSettings();
  rebuildPresetMenu();
  updateSequenceControls();
}

MainWindow::~MainWindow() = default;

// ---------------------------------------------------------------------------------------------
// Building

void MainWindow::buildDocks() {
  params_ = new ParamPanel(this);
  connect(params_, &ParamPanel::paramChanged, this, [this](const QString& key) { paramChanged(key); });
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(params_);
  scroll->setWidgetResizable(true);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setMinimumWidth(250);
  auto* paramDock = new QDockWidget("Parameters", this);
  paramDock->setObjectName("parametersDock");
  paramDock->setWidget(scroll);
  addDockWidget(Qt::LeftDockWidgetArea, paramDock);

  input_ = new InputPanel(this);
  connect(input_, &InputPanel::alignChosen, this, [this](dor::InputSpec::Align a) { setAlign(a); });
  auto* inputDock = new QDockWidget("Input and warnings", this);
  inputDock->setObjectName("inputDock");
  inputDock->setWidget(input_);
  addDockWidget(Qt::LeftDockWidgetArea, inputDock);

  clusters_ = new ClusterPanel(this);
  clusters_->setMinimumWidth(270);
  connect(clusters_, &ClusterPanel::clusterSelected, this, [this](int id) { selectCluster(id); });
  connect(clusters_, &ClusterPanel::flipRequested, this, [this](int id) { flipCluster(id); });
  auto* clusterDock = new QDockWidget("Clusters", this);
  clusterDock->setObjectName("clustersDock");
  clusterDock->setWidget(clusters_);
  addDockWidget(Qt::RightDockWidgetArea, clusterDock);
  tabifyDockWidget(paramDock, inputDock);
  paramDock->raise();
}

void MainWindow::buildStatusBar() {
  busyBar_ = new QProgressBar(this);
  busyBar_->setRange(0, 0);
  busyBar_->setMaximumWidth(110);
  busyBar_->setMaximumHeight(14);
  busyBar_->setToolTip("The pipeline is running");
  busyBar_->hide();
  stageLabel_ = new QLabel(this);
  stageLabel_->hide();
  timesLabel_ = new QLabel(this);
  timesLabel_->setObjectName("stageTimes");
  timesLabel_->setToolTip(
      "Per-stage times of the last run (ms). A parameter change re-runs only the stages after the one it "
      "belongs to: * marks the stages this run recomputed; the others came from the cache.");
  scoreLabel_ = new QLabel(this);
  scoreLabel_->setObjectName("scoreLabel");
  scoreLabel_->setToolTip(
      "The shown result against the ground truth: SA static points kept, DA moving points removed, AA = "
      "sqrt(SA DA), IoU of the moving points (percent; as dor eval prints them)");
  scoreLabel_->hide();
  // Warnings stay in view while they hold: a bad B-to-A transform is the first cause of false
  // removals. The label opens the panel that shows them in full.
  warningLabel_ = new QLabel(this);
  warningLabel_->setObjectName("warningLabel");
  warningLabel_->setStyleSheet("QLabel { color: #c05000; font-weight: bold; }");
  warningLabel_->hide();
  connect(warningLabel_, &QLabel::linkActivated, this, [this] {
    if (auto* d = dock("inputDock")) {
      d->show();
      d->raise();
    }
  });
  statusBar()->addPermanentWidget(warningLabel_);
  statusBar()->addPermanentWidget(scoreLabel_);
  statusBar()->addPermanentWidget(stageLabel_);
  statusBar()->addPermanentWidget(busyBar_);
  statusBar()->addPermanentWidget(timesLabel_);

  connect(runner_, &LiveRunner::stageChanged, this,
          [this](const QString& stage) { stageLabel_->setText("running: " + stage); });
  auto busyChanged = [this] {
    busyBar_->setVisible(busy());
    stageLabel_->setVisible(runner_->busy());
  };
  connect(runner_, &LiveRunner::busyChanged, this, busyChanged);
  connect(loader_, &PairLoader::busyChanged, this, busyChanged);
}

QDockWidget* MainWindow::dock(const QString& objectName) const {
  return findChild<QDockWidget*>(objectName);
}

Viewport* MainWindow::viewport(ViewKind kind) const {
  return views_->view(kind);
}

// Panels narrower on a small screen, so that each view keeps kMinimumViewSize.
void MainWindow::arrangeForScreen() {
  const QScreen* screen = QGuiApplication::primaryScreen();
  const QRect available = screen ? screen->availableGeometry() : QRect(0, 0, 1920, 1080);
  const bool compact = isCompactScreen(available);
  QDockWidget* paramDock = dock("parametersDock");
  QDockWidget* clusterDock = dock("clustersDock");
  resizeDocks({paramDock, clusterDock}, {compact ? 270 : 360, compact ? 300 : 540}, Qt::Horizontal);
}

// ---------------------------------------------------------------------------------------------
// Inputs

void MainWindow::openDemo() {
  loader_->openDemo();
}

void MainWindow::openPair(const QString& a, const QString& b) {
  dor::InputSpec spec;
  spec.a = a.toStdString();
  spec.b = b.toStdString();
  openInputs(spec);
}

void MainWindow::openSequence(const QString& dir, int indexA, int gap) {
  dataFolder_ = QFileInfo(dir).absolutePath();
  statusBar()->showMessage("loading ...");
  loader_->openSequence(dir, static_cast<std::size_t>(std::max(indexA, 0)), gap);
}

void MainWindow::openBag(const BagChoice& bag, int indexA, int gap) {
  dataFolder_ = QFileInfo(bag.file).absolutePath();
  statusBar()->showMessage("reading " + bag.file + " ...");
  loader_->openBag(bag, static_cast<std::size_t>(std::max(indexA, 0)), gap);
}

void MainWindow::askBagTopics(const QString& file) {
  attempt([&] {
    const auto topics = bagTopics(file);
    QSettings s(settings::kOrganisation, settings::kApplication);
    const BagChoice last{s.value(settings::kBagFile).toString(), s.value(settings::kBagTopic).toString(),
                         s.value(settings::kBagPoseTopic).toString()};
    if (const auto choice = dialogs::askBagTopics(this, file, topics, defaultBagChoice(file, topics, last)))
      openBag(*choice);
  });
}

void MainWindow::openCleanedRun(const QString& dir) {
  attempt([&] {
    // The run's parameters (one undoable step) and its first pair at its gap: each pair then
    // shows what dor clean did to its first scan.
    const CleanedRun run = readCleanedRun(dir);
    setParams(run.params);
    if (!run.kitti.isEmpty())
      openSequence(run.kitti, run.first, run.gap);
    else
      openBag(run.bag, run.first, run.gap);
    note(QString("the dor clean run in %1: its input from scan %2, gap %3, its parameters")
             .arg(dir)
             .arg(run.first)
             .arg(run.gap));
  });
}

void MainWindow::openInputs(const dor::InputSpec& spec, const QString& labelsA, const QString& labelsB) {
  const QString first = QString::fromStdString(spec.kitti.empty() ? spec.a : spec.kitti);
  if (!first.isEmpty()) dataFolder_ = QFileInfo(first).absolutePath();
  statusBar()->showMessage("loading ...");
  loader_->open(spec, labelsA, labelsB);
}

const dor::InputSpec& MainWindow::inputSpec() const {
  return loader_->spec();
}

void MainWindow::setAlign(dor::InputSpec::Align align) {
  if (loader_->isDemo() || !pair_) return;
  note("loading the pair again with alignment '" + InputPanel::alignName(align) + "' ...");
  loader_->setAlign(align);
}

void MainWindow::setPair(std::shared_ptr<const dor::FramePair> pair, const QString& description,
                         std::shared_ptr<const GroundTruth> truth) {
  LoadedPair loaded;
  loaded.key = QString::fromStdString(pair->a.source + "\n" + pair->b.source);
  loaded.pair = std::move(pair);
  loaded.truth = truth ? std::move(truth) : std::make_shared<GroundTruth>();
  loaded.description = description;
  onLoaded(loaded);
}

void MainWindow::onLoaded(const LoadedPair& loaded) {
  if (!loaded.stepped && !loader_->isDemo()) {
    const auto& spec = loader_->spec();
    const RecentFiles::Entry entry =
        !spec.kitti.empty() ? RecentFiles::Entry{QString::fromStdString(spec.kitti)}
        : spec.sequence     ? RecentFiles::Entry{QString::fromStdString(spec.sequence->source())}
                        : RecentFiles::Entry{QString::fromStdString(spec.a), QString::fromStdString(spec.b)};
    if (const auto& bag = loader_->bag()) {
      // A recent bag opens with the topics chosen last.
      QSettings s(settings::kOrganisation, settings::kApplication);
      s.setValue(settings::kBagFile, bag->file);
      s.setValue(settings::kBagTopic, bag->topic);
      s.setValue(settings::kBagPoseTopic, bag->poseTopic);
    }
    if (!entry.front().isEmpty()) {
      recent_.add(entry);
      rebuildRecentMenu();
    }
  }
  pair_ = loaded.pair;
  truth_ = loaded.truth;
  recomputed_.clear();
  stages_.clear();
  selectedPoints_.clear();
  pointInfo_.clear();
  clusters_->setPointInfo({});
  clusters_->setClusters(nlohmann::json::array(), {}, -1);
  clusters_->details()->showCluster(nullptr, params(), false);
  views_->setPair(pair_, truth_, loaded.stepped);
  decisions_->setPair(loaded.key, loaded.description, pair_.get());
  const bool truthShown = truth_->any();
  actions_->setTruthAvailable(truthShown);
  if (!truthShown && (colourMode() == ColourMode::Truth || colourMode() == ColourMode::Outcome))
    setColourMode(ColourMode::Height);
  setWindowTitle("dor-gui - " + loaded.description);
  input_->showPair(pair_.get(), truth_.get());
  input_->setAlign(loader_->align(), !loader_->isDemo());
  scoreLabel_->setVisible(false);
  updateRangeControls();
  updateSequenceControls();
  updateStageTimes();
  updateWarnings();
  note(QString("opened %1: A %2 points, B %3 points%4")
           .arg(loaded.description)
           .arg(pair_->a.size())
           .arg(pair_->b.size())
           .arg(decisions_->decisions().empty() ? QString()
                                                : QString("; %1 hand decision(s) of this pair restored")
                                                      .arg(decisions_->decisions().size())));
  runner_->setPair(pair_, params());
  emit pairLoaded();
}

void MainWindow::nextPair() {
  if (!loader_->next()) note("no next pair: the end of the sequence");
}

void MainWindow::previousPair() {
  if (!loader_->previous()) note("no previous pair: the start of the sequence");
}

bool MainWindow::setSequenceGap(int gap) {
  if (loader_->sequence() && gap == loader_->gap()) return true;
  if (!loader_->setGap(gap)) {
    note(loader_->sequence() ? QString("gap %1: the sequence has %2 scans, so at most %3")
                                   .arg(gap)
                                   .arg(loader_->sequence()->size())
                                   .arg(loader_->maxGap())
                             : QString("the gap applies to a sequence; open one first"));
    updateSequenceControls();
    return false;
  }
  return true;
}

void MainWindow::updateSequenceControls() {
  const auto& sequence = loader_->sequence();
  {
    const QSignalBlocker block(gapSpin_);
    gapSpin_->setEnabled(sequence != nullptr);
    gapSpin_->setRange(1, std::max(loader_->maxGap(), 1));
    gapSpin_->setValue(loader_->gap());
  }
  if (!sequence) {
    sequenceLabel_->setText("");
    actions_->next->setEnabled(false);
    actions_->previous->setEnabled(false);
    return;
  }
  const std::size_t a = loader_->index(), b = a + static_cast<std::size_t>(loader_->gap());
  QString text = QString(" pair %1 - %2 of %3 scans").arg(a).arg(b).arg(sequence->size());
  if (b < sequence->size())
    if (const auto ta = sequence->time(a), tb = sequence->time(b); ta && tb)
      text += QString(" (%1 s apart)").arg(fmt(*tb - *ta));
  sequenceLabel_->setText(text + " ");
  actions_->next->setEnabled(b + 1 < sequence->size());
  actions_->previous->setEnabled(a > 0);
}

void MainWindow::handleFiles(const QStringList& paths) {
  if (paths.isEmpty()) return;
  if (paths.size() == 1 && QFileInfo(paths.front()).isDir()) {
    if (isCleanedRun(paths.front()))
      openCleanedRun(paths.front());
    else
      openSequence(paths.front());
    return;
  }
  if (paths.size() == 1 && QFileInfo(paths.front()).suffix().toLower() == "bag") {
    askBagTopics(paths.front());
    return;
  }
  if (paths.size() == 1 && QFileInfo(paths.front()).suffix().toLower() == "json") {
    if (isHandDecisionFile(paths.front()))
      loadHandDecisions(paths.front());
    else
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
  if (paths.size() <= 2 && std::all_of(paths.begin(), paths.end(), [](const QString& p) {
        return QFileInfo(p).suffix().toLower() == "label";
      })) {
    QStringList sorted = paths;
    sorted.sort();
    openInputs(inputSpec(), sorted[0], sorted.size() > 1 ? sorted[1] : QString());
    return;
  }
  if (paths.size() == 1 && isCloudFile(paths.front())) {
    showError("Open two point clouds, A and B, together (got only " + QFileInfo(paths.front()).fileName() +
              ")");
    return;
  }
  showError("Cannot open " + paths.join(", ") +
            ": drop two point clouds (.bin, .pcd, .ply), a sequence folder, a ROS bag (.bag), a dor clean "
            "output folder, a parameter or hand decision file (.json) or ground truth (.label)");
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

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::KeyPress && qobject_cast<QAbstractSpinBox*>(watched)) {
    const auto* key = static_cast<QKeyEvent*>(event);
    if (key->modifiers() == Qt::NoModifier &&
        (key->key() == Qt::Key_PageDown || key->key() == Qt::Key_PageUp)) {
      (key->key() == Qt::Key_PageDown ? actions_->next : actions_->previous)->trigger();
      return true;
    }
  }
  return QMainWindow::eventFilter(watched, event);
}

// ---------------------------------------------------------------------------------------------
// Parameters and runs

const dor::PipelineParams& MainWindow::params() const {
  return params_->params();
}

void MainWindow::applyParams(const dor::PipelineParams& p) {
  applyingParams_ = true;
  params_->setParams(p);
  applyingParams_ = false;
  appliedParams_ = p;
  run();
}

void MainWindow::run() {
  const auto problems = params().validate();
  params_->showProblems(problems);
  if (!problems.empty()) {
    note("not run: " + QString::fromStdString(problems.front()));
    return;
  }
  // The registration runs when the pair loads: new align.* parameters load it again.
  const std::string align = dor::toJson(params()).at("align").dump();
  if (align != loadedAlign_) {
    loadedAlign_ = align;
    loader_->setAlignParams(params().align);
    if (pair_ && pair_->transform.registered) {
      note("registering B to A again with the new align parameters ...");
      loader_->reload();
      return;
    }
  }
  if (pair_) runner_->request(params());
}

void MainWindow::pushParams(const QString& text, const QString& key, dor::PipelineParams before,
                            const dor::PipelineParams& after) {
  appliedParams_ = after;
  undo_->push(new ParamsCommand(text, key, std::move(before), after,
                                [this](const dor::PipelineParams& p) { applyParams(p); }));
}

void MainWindow::setParams(const dor::PipelineParams& p) {
  if (sameParams(p, params())) return;
  const dor::PipelineParams before = appliedParams_;
  applyParams(p);
  pushParams("set the parameters", {}, before, p);
}

void MainWindow::paramChanged(const QString& key) {
  if (applyingParams_) return;
  pushParams(QString("%1 = %2").arg(key).arg(params_->value(key)), key, appliedParams_, params());
  run();
}

bool MainWindow::loadPreset(const QString& path) {
  return attempt([&] {
    const auto p = dor::loadParamsFile(path.toStdString());
    outputFolder_ = QFileInfo(path).absolutePath();
    setParams(p);
    note("loaded parameters from " + path);
  });
}

bool MainWindow::applyPreset(const QString& name) {
  return attempt([&] {
    // A preset sets what it names over the defaults, so presets give the same result in any order.
    setParams(dor::loadPreset(name.toStdString()));
    note("preset " + name);
  });
}

bool MainWindow::savePreset(const QString& path) {
  return attempt([&] {
    const std::string text = dor::toJson(params()).dump(2) + "\n";
    dor::writeFileAtomically(path.toStdString(), [&](std::ostream& out) { out << text; });
    outputFolder_ = QFileInfo(path).absolutePath();
    note("saved parameters to " + path);
  });
}

void MainWindow::rebuildPresetMenu() {
  QMenu* menu = actions_->presets;
  menu->clear();
  const auto presets = dor::listPresets();
  for (const auto& preset : presets) {
    const QString name = QString::fromStdString(preset.name);
    auto* a = menu->addAction(name);
    a->setToolTip(QString::fromStdString(preset.path));
    connect(a, &QAction::triggered, this, [this, name] { applyPreset(name); });
  }
  if (presets.empty()) menu->addAction("(no preset folder found)")->setEnabled(false);
}

bool MainWindow::attempt(const std::function<void()>& work) {
  try {
    work();
    return true;
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::busy() const {
  return loader_->busy() || runner_->busy();
}

void MainWindow::onRunFinished(const RunOutput& output) {
  recomputed_ = output.recomputed;
  stages_ = output.result->stages;
  input_->showResult(output.result.get());
  decisions_->setBase(output.result);
  updateStageTimes();
  emit resultShown();
}

std::shared_ptr<const dor::PipelineResult> MainWindow::result() const {
  return decisions_->shown();
}

// The shown result changed: a run, a hand decision, an undo.
void MainWindow::onShownChanged() {
  const auto shown = decisions_->shown();
  // The selection follows its cluster by its points; a picked point's info is stale now.
  int selected = -1;
  if (shown && !selectedPoints_.empty()) {
    selected = dor::findDecidedCluster(*shown, {selectedFrame_, selectedPoints_, false});
    if (selected < 0) selectedPoints_.clear();
  }
  views_->setHighlight(selected, false, false);
  pointInfo_.clear();
  clusters_->setPointInfo({});
  views_->setMarker({}, false);
  views_->setResult(shown);
  if (!shown) return;
  const int unmatched = decisions_->unmatched();
  if (unmatched)
    note(QString("%1 hand decision(s) find no cluster in this run; they come back with their object")
             .arg(unmatched));
  updateWarnings();
  updateScore();
  updateDetails();
  // The table follows right after the views: the views come first for live tuning.
  if (tableScheduled_) return;
  tableScheduled_ = true;
  QTimer::singleShot(0, this, [this] {
    tableScheduled_ = false;
    refreshClusterTable();
  });
}

void MainWindow::refreshClusterTable() {
  const auto shown = decisions_->shown();
  if (!shown || !pair_) return;
  const auto report = dor::makeReport(*pair_, *shown, params());
  clusters_->setClusters(report.at("clusters"), decisions_->decidedClusters(), selectedCluster());
}

void MainWindow::updateDetails() {
  const auto shown = decisions_->shown();
  const dor::Cluster* c = shown ? clusterById(*shown, selectedCluster()) : nullptr;
  clusters_->details()->showCluster(c, params(), c && decisions_->decidedClusters().count(c->id) > 0);
}

void MainWindow::updateScore() {
  const auto shown = decisions_->shown();
  if (!shown || !truth_ || !truth_->any()) {
    scoreLabel_->hide();
    return;
  }
  const TruthScore score = scoreAgainstTruth(*shown, *truth_);
  input_->showScore(score);
  scoreLabel_->setText(input_->scoreText().replace('\n', "   "));
  scoreLabel_->setVisible(!scoreLabel_->text().isEmpty());
}

QString MainWindow::scoreText() const {
  return scoreLabel_->isHidden() ? QString() : scoreLabel_->text();
}

void MainWindow::flipCluster(int id) {
  QUndoCommand* command = decisions_->flipCommand(id);
  if (!command) return;
  const QString text = command->text();
  undo_->push(command);
  note(text + " by hand (Ctrl+Z undoes)");
}

int MainWindow::selectedCluster() const {
  return views_->highlight();
}

void MainWindow::selectCluster(int id) {
  if (id != selectedCluster()) select(id, true);
}

void MainWindow::select(int id, bool centre) {
  const auto shown = decisions_->shown();
  const dor::Cluster* c = shown && id >= 0 ? clusterById(*shown, id) : nullptr;
  selectedPoints_ = c ? c->indices : std::vector<int>{};
  selectedFrame_ = c ? c->frame : 0;
  clusters_->selectCluster(c ? id : -1, false);
  views_->setHighlight(c ? id : -1, centre);
  updateDetails();
}

bool MainWindow::saveHandDecisions(const QString& path) {
  return attempt([&] {
    if (!pair_) throw std::runtime_error("open a pair first");
    decisions_->save(path.toStdString());
    outputFolder_ = QFileInfo(path).absolutePath();
    note(QString("saved %1 hand decision(s) to %2").arg(decisions_->decisions().size()).arg(path));
  });
}

bool MainWindow::loadHandDecisions(const QString& path) {
  return attempt([&] {
    if (!pair_)
      throw std::runtime_error(path.toStdString() + ": open the pair the decisions belong to first");
    const auto file = dor::loadHandDecisionsFile(path.toStdString());
    if ((!file.input_a.empty() && file.input_a != pair_->a.source) ||
        (!file.input_b.empty() && file.input_b != pair_->b.source))
      note(QString("%1 was made on %2 + %3; applied to this pair by point overlap")
               .arg(path, QString::fromStdString(file.input_a), QString::fromStdString(file.input_b)));
    if (QUndoCommand* command = decisions_->replaceCommand(file.decisions, "load hand decisions"))
      undo_->push(command);
    outputFolder_ = QFileInfo(path).absolutePath();
    note(QString("loaded %1 hand decision(s) from %2").arg(file.decisions.size()).arg(path));
  });
}

// ---------------------------------------------------------------------------------------------
// Views

void MainWindow::refreshViews() {
  views_->refresh();
}

double MainWindow::lastSceneMs() const {
  return views_->lastSceneMs();
}

double MainWindow::lastRenderMs() const {
  return views_->lastRenderMs();
}

void MainWindow::applyCameraPreset(CameraPreset preset) {
  views_->applyCameraPreset(preset);
}

void MainWindow::setCamerasLinked(bool linked) {
  views_->setLinked(linked);
  if (actions_->link->isChecked() != linked) actions_->link->setChecked(linked);
  note(linked ? "cameras linked" : "cameras move separately");
}

bool MainWindow::camerasLinked() const {
  return views_->linked();
}

CameraState MainWindow::cameraState(ViewKind view) const {
  return views_->cameraState(view);
}

void MainWindow::setColourMode(ColourMode mode) {
  if ((mode == ColourMode::Truth || mode == ColourMode::Outcome) && !views_->hasTruth()) {
    note("colour by truth needs ground truth: a sequence with labels/ or File > Load ground truth");
    return;
  }
  views_->setColourMode(mode);
  actions_->showColourMode(mode);
  updateRangeControls();
}

ColourMode MainWindow::colourMode() const {
  return views_->colourMode();
}

void MainWindow::setPointSize(double size) {
  views_->setPointSize(size);
  if (actions_->pointSize->value() != views_->pointSize()) {
    const QSignalBlocker block(actions_->pointSize);
    actions_->pointSize->setValue(views_->pointSize());
  }
}

double MainWindow::pointSize() const {
  return views_->pointSize();
}

void MainWindow::setColourRange(ColourMode mode, const ValueRange& range) {
  if (!views_->setColourRange(mode, range)) note("colour range: the upper end must be above the lower one");
  updateRangeControls();
}

void MainWindow::updateRangeControls() {
  const ColourMode mode = colourMode();
  const bool continuous = mode == ColourMode::Height || mode == ColourMode::Intensity;
  const ValueRange r = views_->colourRange(mode);
  for (auto* s : {actions_->rangeLo, actions_->rangeHi}) {
    s->setEnabled(continuous);
    s->setSuffix(mode == ColourMode::Height ? " m" : "");
  }
  actions_->rangeAuto->setEnabled(continuous);
  const QSignalBlocker b1(actions_->rangeLo), b2(actions_->rangeHi), b3(actions_->rangeAuto);
  actions_->rangeLo->setValue(r.lo);
  actions_->rangeHi->setValue(r.hi);
  actions_->rangeAuto->setChecked(r.automatic);
}

void MainWindow::showPointInfo(const PointRef& ref) {
  if (!pair_ || ref.index < 0) return;
  const auto i = static_cast<std::size_t>(ref.index);
  const dor::Frame& frame = ref.frame == 0 ? pair_->a : pair_->b;
  if (i >= frame.size()) return;
  const auto shown = decisions_->shown();
  const auto& p = (*frame.cloud)[i];
  QString text = QString("%1 point #%2: x %3, y %4, z %5 m; intensity %6")
                     .arg(ref.frame == 0 ? "A" : "B")
                     .arg(ref.index)
                     .arg(fmt(p.x))
                     .arg(fmt(p.y))
                     .arg(fmt(p.z))
                     .arg(fmt(p.intensity, 3));
  if (ref.frame == 1 && shown && shown->b_in_a && i < shown->b_in_a->size()) {
    const auto& q = (*shown->b_in_a)[i];
    text += QString(" (in A's frame: %1, %2, %3)").arg(fmt(q.x)).arg(fmt(q.y)).arg(fmt(q.z));
  }
  int cluster = -1;
  if (shown) {
    const dor::FrameLabels& labels = ref.frame == 0 ? shown->a : shown->b;
    cluster = labels.cluster[i];
    text += QString("; label %1; cluster %2")
                .arg(dor::labelName(static_cast<dor::PointLabel>(labels.labels[i])))
                .arg(cluster < 0 ? QString("none") : QString::number(cluster));
  }
  const std::vector<std::uint32_t>* truth = truth_ ? &truth_->of(ref.frame) : nullptr;
  if (truth && i < truth->size())
    text += QString("; truth class %1%2")
                .arg((*truth)[i] & 0xFFFFu)
                .arg(dor::isMovingClass((*truth)[i]) ? " (moving)" : "");
  // The point's cluster is selected (without moving the cameras: the user is looking there).
  if (cluster != selectedCluster()) select(cluster, false);
  views_->setMarker(ref);
  pointInfo_ = text;
  clusters_->setPointInfo(text);
  statusBar()->showMessage(text, 10000);
  emit pointPicked(text);
}

void MainWindow::clearPointInfo() {
  if (pointInfo_.isEmpty() && views_->marker().index < 0) return;
  pointInfo_.clear();
  clusters_->setPointInfo({});
  views_->setMarker({});
}

QString MainWindow::stageTimesText() const {
  if (stages_.empty()) return {};
  QStringList parts;
  double total = 0;
  for (const auto& s : stages_) {
    const bool redone = std::find(recomputed_.begin(), recomputed_.end(), s.name) != recomputed_.end();
    parts << QString("%1%2 %3").arg(QString::fromStdString(s.name), redone ? "*" : "", fmt(s.ms, 0));
    if (redone) total += s.ms;
  }
  return parts.join("  ") + QString(" ms (*: recomputed, %1 ms)").arg(fmt(total, 0));
}

void MainWindow::updateStageTimes() {
  const QString full = stageTimesText();
  // A small screen shows the sum; the stages are in the tooltip.
  const QScreen* screen = QGuiApplication::primaryScreen();
  QString shown = full;
  if (screen && isCompactScreen(screen->availableGeometry()) && !stages_.empty()) {
    double total = 0;
    for (const auto& s : stages_)
      if (std::find(recomputed_.begin(), recomputed_.end(), s.name) != recomputed_.end()) total += s.ms;
    shown = QString("run %1 ms, %2 of %3 stages recomputed")
                .arg(fmt(total, 0))
                .arg(recomputed_.size())
                .arg(stages_.size());
  }
  timesLabel_->setText(shown);
  timesLabel_->setToolTip(
      full +
      "\n\nA parameter change re-runs only the stages from the one it belongs to; * marks the "
      "stages this run recomputed, the others came from the cache.");
}

// ---------------------------------------------------------------------------------------------
// Exports

bool MainWindow::exportOutputs(const QString& dir) {
  const auto shown = decisions_->shown();
  if (!pair_ || !shown) {
    showError("Nothing to export yet: open a pair and wait for the pipeline");
    return false;
  }
  return attempt([&] {
    dor::writeRunOutputs(dir.toStdString(), *pair_, *shown, params());
    // The hand decisions beside the results, for dor run --overrides.
    decisions_->save((dir + "/overrides.json").toStdString());
    outputFolder_ = QFileInfo(dir).absolutePath();
    note("wrote static_a.pcd, dynamic_a.pcd, labels_a.bin, labels_b.bin, report.json, overrides.json to " +
         dir);
  });
}

bool MainWindow::saveScreenshot(const QString& path, int view, QSize size) {
  if (!pair_) {
    showError("Nothing to save yet: open a pair first");
    return false;
  }
  return attempt([&] {
    writePng(views_->render(view, size), path.toStdString());
    outputFolder_ = QFileInfo(path).absolutePath();
    note("saved " + path);
  });
}

void MainWindow::rebuildRecentMenu() {
  QMenu* menu = actions_->recent;
  menu->clear();
  menu->setToolTipsVisible(true);
  for (const auto& entry : recent_.entries()) {
    auto* a = menu->addAction(RecentFiles::describe(entry));
    a->setToolTip(entry.join("\n"));
    connect(a, &QAction::triggered, this, [this, entry] { handleFiles(entry); });
  }
  menu->setEnabled(!menu->isEmpty());
}

// ---------------------------------------------------------------------------------------------
// Messages and settings

QStringList MainWindow::warnings() const {
  QStringList list;
  const auto base = decisions_->base();
  const auto& source = base ? base->warnings : pair_ ? pair_->warnings : std::vector<std::string>{};
  for (const auto& w : source) list << QString::fromStdString(w);
  return list;
}

void MainWindow::updateWarnings() {
  const QStringList list = warnings();
  for (const QString& w : list)
    if (!shownWarnings_.contains(w)) note("warning: " + w);
  shownWarnings_ = list;
  input_->setWarnings(list);
  warningLabel_->setVisible(!list.isEmpty());
  warningLabel_->setText(
      QString("<a href='#warnings' style='color:#c05000'>%1</a>")
          .arg(list.size() == 1 ? QString("1 warning") : QString("%1 warnings").arg(list.size())));
  warningLabel_->setToolTip(list.join("\n") + "\n(click: the Input panel shows them in full)");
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
  s.setValue(settings::kWindowRect, normalGeometry());
  s.setValue(settings::kWindowMaximised, isMaximized());
  const QScreen* screen = QGuiApplication::primaryScreen();
  const bool compact = screen && isCompactScreen(screen->availableGeometry());
  s.setValue(compact ? settings::kWindowStateCompact : settings::kWindowStateWide, saveState());
  recent_.save(s, settings::kRecentFiles);
  s.setValue(settings::kDataFolder, dataFolder_);
  s.setValue(settings::kOutputFolder, outputFolder_);
  s.setValue(settings::kPointSize, pointSize());
  s.setValue(settings::kColourMode, static_cast<int>(colourMode()));
  s.setValue(settings::kLinkCameras, camerasLinked());
  s.setValue(settings::kSequenceGap, loader_->gap());
}

void MainWindow::restoreSettings() {
  QSettings s(settings::kOrganisation, settings::kApplication);
  const QScreen* screen = QGuiApplication::primaryScreen();
  const QRect available = screen ? screen->availableGeometry() : QRect(0, 0, 1920, 1080);
  std::optional<QRect> saved;
  if (s.contains(settings::kWindowRect)) saved = s.value(settings::kWindowRect).toRect();
  const bool fits = saved && available.contains(*saved);
  // A window manager adds a title bar and borders around the client area.
  const QSize frame = QGuiApplication::platformName() == "xcb" ? QSize(8, 34) : QSize(0, 0);
  setGeometry(initialGeometry(saved, available, kPreferredWindowSize, frame));
  arrangeForScreen();
  const bool compact = isCompactScreen(available);
  if (fits)
    restoreState(s.value(compact ? settings::kWindowStateCompact : settings::kWindowStateWide).toByteArray());
  if (fits && s.value(settings::kWindowMaximised, false).toBool()) setWindowState(Qt::WindowMaximized);
  recent_.load(s, settings::kRecentFiles);
  rebuildRecentMenu();
  dataFolder_ = s.value(settings::kDataFolder).toString();
  outputFolder_ = s.value(settings::kOutputFolder, QDir::homePath()).toString();
  setPointSize(s.value(settings::kPointSize, 2.0).toDouble());
  const int mode = s.value(settings::kColourMode, 0).toInt();
  // Truth modes wait for a pair with ground truth.
  if (mode >= 0 && mode < kColourModeCount) setColourMode(static_cast<ColourMode>(mode));
  setCamerasLinked(s.value(settings::kLinkCameras, true).toBool());
  loader_->setGap(std::max(s.value(settings::kSequenceGap, 1).toInt(), 1));
}

bool MainWindow::confirmClose() {
  const QStringList pairs = decisions_->unsavedPairs();
  if (pairs.isEmpty()) return true;
  switch (dialogs::askBeforeClose(this, pairs)) {
    case dialogs::CloseAnswer::Discard:
      return true;
    case dialogs::CloseAnswer::Cancel:
      return false;
    case dialogs::CloseAnswer::Save: {
      const QString folder =
          QFileDialog::getExistingDirectory(this, "Save the hand decisions into a folder", outputFolder_);
      if (folder.isEmpty()) return false;
      return attempt([&] {
        const QStringList written = decisions_->saveUnsaved(folder);
        outputFolder_ = folder;
        note("saved " + written.join(", "));
      });
    }
  }
  return false;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!confirmClose()) {
    event->ignore();
    return;
  }
  saveSettings();
  event->accept();
}

}  // namespace dor::ui
