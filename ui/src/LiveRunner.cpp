#include "dor/ui/LiveRunner.hpp"

#include <pthread.h>

#include <QTimer>
#include <chrono>

#include "dor/core/Pipeline.hpp"
#include "dor/ui/QtProgress.hpp"

namespace dor::ui {

LiveRunner::LiveRunner(QObject* parent)
    : QObject(parent), debounce_(new QTimer(this)), progress_(new QtProgressObserver(this)) {
  qRegisterMetaType<dor::ui::RunOutput>("dor::ui::RunOutput");
  debounce_->setSingleShot(true);
  debounce_->setInterval(120);
  connect(debounce_, &QTimer::timeout, this, [this] { dispatch(); });
  connect(progress_, &QtProgressObserver::stageChanged, this, &LiveRunner::stageChanged);
  connect(this, &LiveRunner::runEnded, this, &LiveRunner::collect, Qt::QueuedConnection);
  worker_ = std::thread([this] { work(); });
}

LiveRunner::~LiveRunner() {
  progress_->requestCancel();
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  worker_.join();
}

void LiveRunner::work() {
  pthread_setname_np(pthread_self(), "dor pipeline");
  // Created, used and destroyed on this thread only.
  std::unique_ptr<dor::IncrementalPipeline> pipeline;
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || job_; });
      if (stopping_) return;
      job = std::move(*job_);
      job_.reset();
    }
    Ended ended{job.output, {}, false};
    try {
      if (job.pair) pipeline = std::make_unique<dor::IncrementalPipeline>(job.pair);
      if (!pipeline) throw std::runtime_error("no frame pair loaded");
      const auto start = std::chrono::steady_clock::now();
      auto result = std::make_shared<dor::PipelineResult>(pipeline->run(job.output->params, progress_));
      job.output->wallMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      job.output->recomputed = pipeline->lastRecomputed();
      job.output->result = std::move(result);
    } catch (const dor::Cancelled&) {
      ended.cancelled = true;
    } catch (const std::exception& e) {
      ended.error = QString::fromStdString(e.what());
    }
    {
      std::lock_guard lock(mutex_);
      ended_ = std::move(ended);
    }
    emit runEnded(QPrivateSignal{});
  }
}

void LiveRunner::setDebounceMs(int ms) {
  debounce_->setInterval(ms);
}
int LiveRunner::debounceMs() const {
  return debounce_->interval();
}

void LiveRunner::setPair(std::shared_ptr<const dor::FramePair> pair, const dor::PipelineParams& params) {
  newPair_ = std::move(pair);
  runNow(params);
}

void LiveRunner::request(const dor::PipelineParams& params) {
  params_ = params;
  ++serial_;
  pending_ = true;
  if (running_) progress_->requestCancel();
  setBusy(true);
  if (debounce_->interval() <= 0)
    dispatch();
  else
    debounce_->start();
}

void LiveRunner::runNow(const dor::PipelineParams& params) {
  params_ = params;
  ++serial_;
  pending_ = true;
  if (running_) progress_->requestCancel();
  setBusy(true);
  debounce_->stop();
  dispatch();
}

void LiveRunner::dispatch() {
  if (running_) return;  // done() dispatches the pending request
  if (!pending_) return;
  pending_ = false;
  running_ = true;
  progress_->reset();
  auto output = std::make_shared<RunOutput>();
  output->params = params_;
  output->serial = serial_;
  {
    std::lock_guard lock(mutex_);
    job_ = Job{std::move(output), std::move(newPair_)};
  }
  newPair_.reset();
  wake_.notify_one();
}

void LiveRunner::collect() {
  std::optional<Ended> ended;
  {
    std::lock_guard lock(mutex_);
    ended.swap(ended_);
  }
  if (ended) done(*ended);
}

void LiveRunner::done(const Ended& ended) {
  running_ = false;
  const bool stale = ended.output->serial != serial_;
  if (!ended.cancelled && !stale) {
    if (!ended.error.isEmpty())
      emit failed(ended.error);
    else
      emit finished(*ended.output);
  }
  if (pending_ && !debounce_->isActive()) dispatch();
  setBusy(running_ || pending_);
}

void LiveRunner::setBusy(bool busy) {
  if (busy == busy_) return;
  busy_ = busy;
  emit busyChanged(busy);
}

}  // namespace dor::ui
