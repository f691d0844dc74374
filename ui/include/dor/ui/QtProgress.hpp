#pragma once

#include <QObject>
#include <QString>
#include <atomic>

#include "dor/core/Progress.hpp"

namespace dor::ui {

// The Qt adapter of the core's progress interface. The pipeline calls it on its worker thread;
// the signal reaches GUI objects through a queued connection.
class QtProgressObserver : public QObject, public dor::ProgressObserver {
  Q_OBJECT
 public:
  explicit QtProgressObserver(QObject* parent = nullptr) : QObject(parent) {}

  void stageStarted(const std::string& stage) override { emit stageChanged(QString::fromStdString(stage)); }
  bool cancelRequested() const override { return cancel_.load(); }

  void requestCancel() { cancel_ = true; }
  void reset() { cancel_ = false; }

 signals:
  void stageChanged(const QString& stage);

 private:
  std::atomic<bool> cancel_{false};
};

}  // namespace dor::ui
