#pragma once

#include <QObject>
#include <QString>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "dor/core/Params.hpp"

class QTimer;

namespace dor {
struct FramePair;
struct PipelineResult;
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
// Jobs and their results cross between the threads through one mutex, not through Qt's event
// queue, so that ThreadSanitizer sees every hand-off (Qt's own locks are invisible to it).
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
  // Emitted by the worker when a run has ended; queued to this object's thread.
  void runEnded(QPrivateSignal);

 private:
  struct Job {
    std::shared_ptr<RunOutput> output;
    std::shared_ptr<const dor::FramePair> pair;  // a new pair, or null for the current one
  };
  struct Ended {
    std::shared_ptr<RunOutput> output;
    QString error;
    bool cancelled = false;
  };

  void work();  // the worker thread
  void dispatch();
  void collect();
  void done(const Ended& ended);
  void setBusy(bool busy);

  QTimer* debounce_;
  QtProgressObserver* progress_;
  std::shared_ptr<const dor::FramePair> newPair_;  // handed to the worker on the next run
  dor::PipelineParams params_;
  std::uint64_t serial_ = 0;  // bumped by every request; a result with an older one is stale
  bool running_ = false, pending_ = false, busy_ = false;

  std::mutex mutex_;  // guards job_, ended_ and stopping_
  std::condition_variable wake_;
  std::optional<Job> job_;
  std::optional<Ended> ended_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace dor::ui
