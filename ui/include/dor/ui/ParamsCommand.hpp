#pragma once

#include <QElapsedTimer>
#include <QString>
#include <QUndoCommand>
#include <functional>

#include "dor/core/Params.hpp"

namespace dor::ui {

// A parameter change on the window's undo stack, next to the hand decisions. The change is
// already shown when the command is pushed (the user moved a slider), so its first redo does
// nothing; later ones, and undo, hand the parameters to `apply`. Consecutive changes of one key
// within a second and a half merge into one step, so a slider drag undoes in one go.
class ParamsCommand : public QUndoCommand {
 public:
  static constexpr int kId = 0x504152;  // "PAR"
  static constexpr int kMergeMs = 1500;
  using Apply = std::function<void(const dor::PipelineParams&)>;
  // `key`: the parameter changed, or empty for a change of several (a preset, a reset).
  ParamsCommand(const QString& text, const QString& key, dor::PipelineParams before,
                dor::PipelineParams after, Apply apply);

  void redo() override;
  void undo() override;
  int id() const override { return kId; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  QString key_;
  dor::PipelineParams before_, after_;
  Apply apply_;
  QElapsedTimer age_;
  bool pushed_ = false;
};

}  // namespace dor::ui
