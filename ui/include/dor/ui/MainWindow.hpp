#pragma once

#include <QMainWindow>
#include <QPointer>
#include <QSize>
#include <QString>
#include <QStringList>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dor/core/Inputs.hpp"
#include "dor/core/Params.hpp"
#include "dor/ui/Camera.hpp"
#include "dor/ui/ColourMaps.hpp"
#include "dor/ui/DatasetInputs.hpp"
#include "dor/ui/GroundTruth.hpp"
#include "dor/ui/RecentFiles.hpp"
#include "dor/ui/ViewScene.hpp"

class QAction;
class QDockWidget;
class QLabel;
class QMessageBox;
class QProgressBar;
class QSpinBox;
class QUndoStack;

namespace dor {
struct FramePair;
struct PipelineResult;
}  // namespace dor

namespace dor::ui {

class ClusterPanel;
class HandDecisionModel;
class HelpOverlay;
class InputPanel;
class LiveRunner;
class PairLoader;
class ParamPanel;
class ViewController;
class Viewport;
struct LoadedPair;
struct RunOutput;
struct WindowActions;

// The inspection window. It wires the parts that do the work: the pair loader (inputs, sequence
// stepping), the live runner (pipeline re-runs), the hand decision model (overrides and their
// undo), the view controller (the four views), the panels (parameters, clusters and their
// evidence, input and warnings) and the actions (WindowActions).
//
// Everything a test needs is reachable through public methods and signals; errors go through
// errorOccurred (and a non-modal box). This API is kept stable for the tests in tests/ui.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Inputs. Loading runs in the background; pairLoaded or errorOccurred follows. openInputs
  // takes the same description as `dor run` and `--headless` (every option honoured);
  // `labelsA`/`labelsB` are ground truth files (SemanticKITTI .label).
  void openDemo();
  void openPair(const QString& a, const QString& b);
  // `gap` 0: the gap of the sequence shown last.
  void openSequence(const QString& dir, int indexA = 0, int gap = 0);
  // A ROS bag's scans, stepped through as a sequence.
  void openBag(const BagChoice& bag, int indexA = 0, int gap = 0);
  // Asks for the scan and pose topics of a bag (preset to the last choice), then opens it.
  void askBagTopics(const QString& file);
  // The input of a `dor clean` output folder (its clean.json) with that run's parameters and
  // gap, from its first scan: each pair shows what the run did to its first scan.
  void openCleanedRun(const QString& dir);
  void openInputs(const dor::InputSpec& spec, const QString& labelsA = {}, const QString& labelsB = {});
  // Shows a pair made elsewhere (tests, bench); `truth` may be null.
  void setPair(std::shared_ptr<const dor::FramePair> pair, const QString& description,
               std::shared_ptr<const GroundTruth> truth = nullptr);
  void nextPair();
  void previousPair();
  // Returns false (and changes nothing) for a gap the open sequence does not allow.
  bool setSequenceGap(int gap);
  // The one handler of dropped (and dialog-chosen) files: two clouds open as a pair, a folder
  // as a sequence (a dor clean output folder as its run), a .bag through its topics, a .json as
  // parameters (or hand decisions, by its content).
  void handleFiles(const QStringList& paths);
  // Loads the shown input again with another B-to-A alignment.
  void setAlign(dor::InputSpec::Align align);
  const dor::InputSpec& inputSpec() const;

  // Parameters. Changes (sliders, presets, resets) are undoable, on the same stack as the hand
  // decisions.
  void setParams(const dor::PipelineParams& params);
  const dor::PipelineParams& params() const;
  bool loadPreset(const QString& path);  // a parameter file
  bool savePreset(const QString& path);
  // A named preset of dor::listPresets() (the Presets menu, dor-gui --preset).
  bool applyPreset(const QString& name);

  // The result as shown: the last run with the hand decisions applied.
  std::shared_ptr<const dor::PipelineResult> result() const;
  std::shared_ptr<const dor::FramePair> pair() const { return pair_; }
  std::shared_ptr<const GroundTruth> truth() const { return truth_; }
  const std::vector<std::string>& lastRecomputed() const { return recomputed_; }
  bool busy() const;
  QStringList warnings() const;  // of the shown result: its input and its pipeline run
  void selectCluster(int id);
  int selectedCluster() const;
  void flipCluster(int id);  // undoable

  // Hand decisions: kept per pair while the window is open; saved as JSON that
  // `dor run --overrides FILE` reads. Return false after reporting the error.
  HandDecisionModel* handDecisions() const { return decisions_; }
  bool saveHandDecisions(const QString& path);
  bool loadHandDecisions(const QString& path);

  // Exports (what dor run writes, plus overrides.json). The folder is created when missing.
  bool exportOutputs(const QString& dir);
  // `view` in 0..3 (ViewKind) or -1 for the grid. Point size and text scale with the size.
  bool saveScreenshot(const QString& path, int view, QSize size);

  // Views
  void setColourMode(ColourMode mode);
  ColourMode colourMode() const;
  void setPointSize(double size);
  double pointSize() const;
  bool camerasLinked() const;
  void applyCameraPreset(CameraPreset preset);
  void setCamerasLinked(bool linked);
  CameraState cameraState(ViewKind view) const;
  void setColourRange(ColourMode mode, const ValueRange& range);  // automatic = true: auto
  // A picked point: its info in the cluster panel, its marker in the views, its cluster selected.
  void showPointInfo(const PointRef& point);
  QString pointInfo() const { return pointInfo_; }
  // The live score against the ground truth (status bar), empty without truth.
  QString scoreText() const;

  ParamPanel* paramPanel() const { return params_; }
  ClusterPanel* clusterPanel() const { return clusters_; }
  InputPanel* inputPanel() const { return input_; }
  LiveRunner* runner() const { return runner_; }
  PairLoader* loader() const { return loader_; }
  ViewController* views() const { return views_; }
  Viewport* viewport(ViewKind kind) const;
  QUndoStack* undoStack() const { return undo_; }
  HelpOverlay* helpOverlay() const { return help_; }
  QSpinBox* gapBox() const { return gapSpin_; }
  QDockWidget* dock(const QString& objectName) const;
  RecentFiles& recentFiles() { return recent_; }
  QString stageTimesText() const;
  // Error messages also open a non-modal message box unless turned off (tests).
  void setErrorDialogsEnabled(bool on) { errorDialogs_ = on; }
  // Rebuilds and renders the views now (tests, bench).
  void refreshViews();
  // Scene rebuild and render times of the last view update (ms).
  double lastSceneMs() const;
  double lastRenderMs() const;

 signals:
  void filesDropped(const QStringList& paths);
  void pairLoaded();
  void resultShown();  // a new result is in the views and rendered
  void errorOccurred(const QString& message);
  void statusMessage(const QString& message);
  void pointPicked(const QString& description);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  friend struct WindowActions;
  void buildDocks();
  void buildStatusBar();
  void arrangeForScreen();
  void onLoaded(const LoadedPair& loaded);
  void onRunFinished(const RunOutput& output);
  void onShownChanged();
  void updateWarnings();
  void refreshClusterTable();
  void updateDetails();
  void updateScore();
  void updateStageTimes();
  void updateSequenceControls();
  void updateRangeControls();
  void showError(const QString& message);
  // Runs `work`; an exception it throws becomes an error message. Returns whether it succeeded.
  bool attempt(const std::function<void()>& work);
  // Selects cluster `id` (-1: none) in the list, the views and the details.
  void select(int id, bool centre);
  void note(const QString& message);
  void paramChanged(const QString& key);
  // Shows `params` in the panel and runs them (the undo commands' way in).
  void applyParams(const dor::PipelineParams& params);
  // Runs the shown parameters (or loads the pair again when the registration's changed).
  void run();
  // `before` by value: it is often appliedParams_ itself, which this changes.
  void pushParams(const QString& text, const QString& key, dor::PipelineParams before,
                  const dor::PipelineParams& after);
  void clearPointInfo();
  void rebuildRecentMenu();
  void rebuildPresetMenu();
  void saveSettings();
  void restoreSettings();
  // Asks before a close that would lose hand decisions; true when the window may close.
  bool confirmClose();

  ViewController* views_ = nullptr;
  ParamPanel* params_ = nullptr;
  ClusterPanel* clusters_ = nullptr;
  InputPanel* input_ = nullptr;
  LiveRunner* runner_ = nullptr;
  PairLoader* loader_ = nullptr;
  HandDecisionModel* decisions_ = nullptr;
  HelpOverlay* help_ = nullptr;
  QUndoStack* undo_ = nullptr;
  std::unique_ptr<WindowActions> actions_;
  QProgressBar* busyBar_ = nullptr;
  QLabel* stageLabel_ = nullptr;
  QLabel* warningLabel_ = nullptr;
  QLabel* timesLabel_ = nullptr;
  QLabel* scoreLabel_ = nullptr;
  QLabel* sequenceLabel_ = nullptr;
  QSpinBox* gapSpin_ = nullptr;
  QPointer<QMessageBox> errorBox_;

  std::shared_ptr<const dor::FramePair> pair_;
  std::shared_ptr<const GroundTruth> truth_;
  std::vector<std::string> recomputed_;
  std::vector<dor::StageStats> stages_;
  QStringList shownWarnings_;
  dor::PipelineParams appliedParams_;  // what the undo stack last recorded
  std::string loadedAlign_;            // the align group the loader was given last (JSON)
  // The selected cluster, kept by its points so that it stays selected through re-runs.
  std::vector<int> selectedPoints_;
  int selectedFrame_ = 0;
  RecentFiles recent_;
  QString dataFolder_, outputFolder_;
  QString pointInfo_;
  bool tableScheduled_ = false;
  bool errorDialogs_ = true;
  bool applyingParams_ = false;
};

}  // namespace dor::ui
