#pragma once

#include <QMainWindow>
#include <QPointer>
#include <QSize>
#include <QString>
#include <QStringList>
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "dor/core/Inputs.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/Params.hpp"
#include "dor/ui/Camera.hpp"
#include "dor/ui/ColourMaps.hpp"
#include "dor/ui/RecentFiles.hpp"
#include "dor/ui/ViewScene.hpp"

class QAction;
class QActionGroup;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QMenu;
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
class HelpOverlay;
class LiveRunner;
class ParamPanel;
class Viewport;
struct RunOutput;

// The inspection window: four linked views, the parameter panel with live re-runs, the
// cluster list with hand overrides, files, exports. Everything a test needs is reachable
// through public methods and signals; errors go through errorOccurred (and a non-modal box).
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Inputs. Loading runs in the background; pairLoaded or errorOccurred follows.
  void openDemo();
  void openPair(const QString& a, const QString& b);
  void openSequence(const QString& dir, int indexA = 0);
  void openInputs(const dor::InputSpec& spec);
  void setPair(std::shared_ptr<const dor::FramePair> pair, const QString& description);
  void nextPair();
  void previousPair();
  void setSequenceGap(int gap);
  // The one handler of dropped (and dialog-chosen) files: two clouds open as a pair, a folder
  // as a sequence, a .json as parameters.
  void handleFiles(const QStringList& paths);

  // Parameters
  void setParams(const dor::PipelineParams& params);
  const dor::PipelineParams& params() const;
  bool loadPreset(const QString& path);
  bool savePreset(const QString& path);

  // The result as shown: the last run with the hand overrides applied.
  std::shared_ptr<const dor::PipelineResult> result() const { return shown_; }
  std::shared_ptr<const dor::FramePair> pair() const { return pair_; }
  const std::vector<std::string>& lastRecomputed() const { return recomputed_; }
  bool busy() const;
  QStringList warnings() const;  // of the shown result: its input and its pipeline run
  void selectCluster(int id);
  int selectedCluster() const { return highlight_; }
  void flipCluster(int id);  // undoable

  // Exports. Return false after reporting the error.
  bool exportOutputs(const QString& dir);
  // `view` in 0..3 (ViewKind) or -1 for the grid.
  bool saveScreenshot(const QString& path, int view, QSize size);

  // Views
  void setColourMode(ColourMode mode);
  ColourMode colourMode() const { return style_.mode; }
  void setPointSize(double size);
  double pointSize() const { return style_.pointSize; }
  bool camerasLinked() const;
  void applyCameraPreset(CameraPreset preset);
  void setCamerasLinked(bool linked);
  CameraState cameraState(ViewKind view) const;
  void setColourRange(ColourMode mode, const ValueRange& range);  // automatic = true: auto
  void showPointInfo(const PointRef& point);
  QString pointInfo() const { return pointInfo_; }

  ParamPanel* paramPanel() const { return params_; }
  ClusterPanel* clusterPanel() const { return clusters_; }
  LiveRunner* runner() const { return runner_; }
  Viewport* viewport(ViewKind kind) const { return views_[static_cast<std::size_t>(kind)]; }
  QUndoStack* undoStack() const { return undo_; }
  HelpOverlay* helpOverlay() const { return help_; }
  RecentFiles& recentFiles() { return recent_; }
  QString stageTimesText() const;
  // Error messages also open a non-modal message box unless turned off (tests).
  void setErrorDialogsEnabled(bool on) { errorDialogs_ = on; }
  // Rebuilds and renders the views now (tests, bench).
  void refreshViews();
  // Scene rebuild and render times of the last view update (ms).
  double lastSceneMs() const { return lastSceneMs_; }
  double lastRenderMs() const { return lastRenderMs_; }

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

 private:
  struct ClusterKey {
    int frame;
    std::size_t size;
    std::size_t hash;
    bool operator<(const ClusterKey& o) const;
  };
  void buildActions();
  void buildDocks();
  // Loads on a pool thread; `load` may fill in the sequence it opened.
  void loadAsync(const QString& description, const RecentFiles::Entry& entry,
                 std::function<std::shared_ptr<dor::FramePair>(std::optional<dor::KittiSequence>&)> load,
                 bool keepCamera, std::size_t sequenceIndex = 0);
  void openSequenceAt(const QString& dir, std::size_t indexA, bool keepCamera);
  void onRunFinished(const RunOutput& output);
  void rebuildShown();
  void updateWarnings();
  void refreshClusterTable();
  void updateViews();
  void renderViews(const std::vector<int>& which);
  void scheduleRender(const std::vector<int>& which);
  void updateStageTimes();
  void updateSequenceLabel();
  void updateRangeControls();
  void showError(const QString& message);
  void note(const QString& message);
  void paramChanged();
  void setOverride(const ClusterKey& key, std::optional<bool> dynamic);
  std::optional<ClusterKey> keyOf(int clusterId) const;
  int idOf(const ClusterKey& key) const;
  void rebuildRecentMenu();
  void saveSettings();
  void restoreSettings();
  void openPairDialog();
  void openSequenceDialog();
  void loadPresetDialog();
  void savePresetDialog();
  void exportDialog();
  void screenshotDialog();
  ViewStyle styleFor(ViewKind kind) const;
  SceneData sceneData() const;
  Vec3 sensorOrigin() const;

  std::array<Viewport*, kViewCount> views_{};
  std::unique_ptr<CameraLink> link_;
  ParamPanel* params_ = nullptr;
  ClusterPanel* clusters_ = nullptr;
  LiveRunner* runner_ = nullptr;
  HelpOverlay* help_ = nullptr;
  QUndoStack* undo_ = nullptr;
  QProgressBar* busyBar_ = nullptr;
  QLabel* stageLabel_ = nullptr;
  QLabel* warningLabel_ = nullptr;
  QStringList shownWarnings_;
  QLabel* timesLabel_ = nullptr;
  QLabel* sequenceLabel_ = nullptr;
  QSpinBox* gapSpin_ = nullptr;
  QComboBox* colourCombo_ = nullptr;
  QDoubleSpinBox* pointSizeSpin_ = nullptr;
  QDoubleSpinBox* rangeLo_ = nullptr;
  QDoubleSpinBox* rangeHi_ = nullptr;
  QCheckBox* rangeAuto_ = nullptr;
  QAction* linkAction_ = nullptr;
  QAction* nextAction_ = nullptr;
  QAction* previousAction_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QPointer<QMessageBox> errorBox_;

  std::shared_ptr<const dor::FramePair> pair_;
  std::shared_ptr<const dor::PipelineResult> base_;   // as the pipeline returned it
  std::shared_ptr<const dor::PipelineResult> shown_;  // with the overrides
  std::vector<std::string> recomputed_;
  std::vector<dor::StageStats> stages_;
  std::map<ClusterKey, bool> overrides_;
  std::optional<dor::KittiSequence> sequence_;
  std::size_t sequenceIndex_ = 0;
  int gap_ = 1;
  QString description_;
  std::uint64_t loadSerial_ = 0;
  bool loading_ = false;
  bool cameraPlaced_ = false;
  ViewStyle style_;
  AutoRanges autoRanges_;
  std::optional<ValueRange> heightOverride_, intensityOverride_;
  int highlight_ = -1;
  std::optional<ClusterKey> highlightKey_;
  RecentFiles recent_;
  QString lastFolder_;
  QString pointInfo_;
  std::vector<int> renderQueue_;
  bool renderScheduled_ = false, tableScheduled_ = false;
  bool errorDialogs_ = true;
  double lastSceneMs_ = 0, lastRenderMs_ = 0;
};

}  // namespace dor::ui
