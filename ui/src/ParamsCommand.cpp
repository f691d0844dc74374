#include "dor/ui/ParamsCommand.hpp"

namespace dor::ui {

ParamsCommand::ParamsCommand(const QString& text, const QString& key, dor::PipelineParams before,
                             dor::PipelineParams after, Apply apply)
    : QUndoCommand(text),
      key_(key),
      before_(std::move(before)),
      after_(std::move(after)),
      apply_(std::move(apply)) {
  age_.start();
}

void ParamsCommand::redo() {
  if (!pushed_) {
    pushed_ = true;
    return;
  }
  apply_(after_);
}

void ParamsCommand::undo() {
  apply_(before_);
}

bool ParamsCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = static_cast<const ParamsCommand*>(other);
  if (key_.isEmpty() || next->key_ != key_ || age_.elapsed() > kMergeMs) return false;
  after_ = next->after_;
  setText(next->text());
  age_.restart();
  return true;
}

}  // namespace dor::ui
