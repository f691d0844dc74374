#pragma once

#include <QObject>
#include <QString>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dor/core/Params.hpp"

class QThread;
class QTimer;

namespace dor {
struct FramePair;
struct PipelineResult;
class IncrementalPipeline;
}  // namespace dor

namespace dor::ui {

class QtProgressObserver;

struct RunOutput {
  std::shared_ptr<const dor::PipelineResult> result;
  std::vector<std::string> recomputed;  // IncrementalPipeline::lastRecomputed() of this run
  dor::PipelineParams params;
  double wallMs = 0;  // the run on the worker, queueing excluded
  std::uint64_t serial = 0;
};

// Runs the pipeline for live tuning. One worker thread owns the IncrementalPipeline (which is
// not thread-safe), so a parameter change recomputes only the stages downstream of it.
// Requests are debounced; a request made while a run is going cancels it (between stages) and
// a result for parameters that have changed since is dropped, so only the newest one shows.
class LiveRunner : public QObject {
  Q_OBJECT
 public:
  explicit LiveRunner(QObject* parent = nullptr);
  ~LiveRunner() override;

  // A new frame pair; runs at once with `params`.
  void setPair(std::shared_ptr<const dor::FramePair> pair, const dor::PipelineParams& params);
  // Debounced run with these parameters.
  void request(const dor::PipelineParams& params);
  void runNow(const dor::PipelineParams& params);

  void setDebounceMs(int ms);
  int debounceMs() const;
  bool busy() const { return running_ || pending_; }

 signals:
  void busyChanged(bool busy);
  void stageChanged(const QString& stage);
  void finished(const dor::ui::RunOutput& output);
  void failed(const QString& message);

 private:
  void dispatch();
  void done(const std::shared_ptr<RunOutput>& output, const QString& error, bool cancelled);
  void setBusy(bool busy);

  QThread* thread_;
  QObject* worker_;  // lives in thread_; runs the jobs
  QTimer* debounce_;
  QtProgressObserver* progress_;
  std::unique_ptr<dor::IncrementalPipeline> pipeline_;  // touched on the worker thread only
  std::shared_ptr<const dor::FramePair> newPair_;       // handed to the worker on the next run
  dor::PipelineParams params_;
  std::uint64_t serial_ = 0;  // bumped by every request; a result with an older one is stale
  bool running_ = false, pending_ = false, busy_ = false;
};

}  // namespace dor::ui
