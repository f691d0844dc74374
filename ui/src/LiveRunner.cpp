#include "dor/ui/LiveRunner.hpp"

#include <QThread>
#include <QTimer>
#include <chrono>

#include "dor/core/Pipeline.hpp"
#include "dor/ui/QtProgress.hpp"

namespace dor::ui {

LiveRunner::LiveRunner(QObject* parent)
    : QObject(parent),
      thread_(new QThread(this)),
      worker_(new QObject),
      debounce_(new QTimer(this)),
      progress_(new QtProgressObserver(this)) {
  qRegisterMetaType<dor::ui::RunOutput>("dor::ui::RunOutput");
  thread_->setObjectName("dor pipeline");
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_->start();
  debounce_->setSingleShot(true);
  debounce_->setInterval(120);
  connect(debounce_, &QTimer::timeout, this, [this] { dispatch(); });
  connect(progress_, &QtProgressObserver::stageChanged, this, &LiveRunner::stageChanged);
}

LiveRunner::~LiveRunner() {
  progress_->requestCancel();
  // The pipeline is destroyed on the worker thread that owns it, then the thread stops.
  QMetaObject::invokeMethod(
      worker_, [this] { pipeline_.reset(); }, Qt::BlockingQueuedConnection);
  thread_->quit();
  thread_->wait();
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
  auto pair = std::move(newPair_);
  newPair_.reset();
  QMetaObject::invokeMethod(
      worker_,
      [this, output, pair] {
        QString error;
        bool cancelled = false;
        try {
          if (pair) pipeline_ = std::make_unique<dor::IncrementalPipeline>(pair);
          if (!pipeline_) throw std::runtime_error("no frame pair loaded");
          const auto start = std::chrono::steady_clock::now();
          auto result = std::make_shared<dor::PipelineResult>(pipeline_->run(output->params, progress_));
          output->wallMs =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
          output->recomputed = pipeline_->lastRecomputed();
          output->result = std::move(result);
        } catch (const dor::Cancelled&) {
          cancelled = true;
        } catch (const std::exception& e) {
          error = QString::fromStdString(e.what());
        }
        QMetaObject::invokeMethod(
            this, [this, output, error, cancelled] { done(output, error, cancelled); }, Qt::QueuedConnection);
      },
      Qt::QueuedConnection);
}

void LiveRunner::done(const std::shared_ptr<RunOutput>& output, const QString& error, bool cancelled) {
  running_ = false;
  const bool stale = output->serial != serial_;
  if (!cancelled && !stale) {
    if (!error.isEmpty())
      emit failed(error);
    else
      emit finished(*output);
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
