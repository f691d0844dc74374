#pragma once

#include <QObject>
#include <QString>
#include <QStringList>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "dor/core/HandDecisions.hpp"

class QUndoCommand;

namespace dor::ui {

// The hand decisions of every pair opened in the window, and the result as shown: the last
// pipeline run with the current pair's decisions applied (dor::applyHandDecisions, the same
// matching `dor run --overrides` uses, so a decision follows its object through re-clustering).
// Changes go through undo commands. No widgets: tests drive it directly.
class HandDecisionModel : public QObject {
  Q_OBJECT
 public:
  using Decisions = std::vector<dor::HandDecision>;
  explicit HandDecisionModel(QObject* parent = nullptr);
  ~HandDecisionModel() override;

  // Switches to pair `key`; the decisions it had when last shown come back. The run is cleared
  // until setBase. `pair` gives the inputs' names for saved files.
  void setPair(const QString& key, const QString& description, const dor::FramePair* pair);
  const QString& pairKey() const { return key_; }
  // A new pipeline run of the current pair.
  void setBase(std::shared_ptr<const dor::PipelineResult> base);
  std::shared_ptr<const dor::PipelineResult> base() const { return base_; }
  std::shared_ptr<const dor::PipelineResult> shown() const { return shown_; }

  const Decisions& decisions() const { return decisions(key_); }
  const Decisions& decisions(const QString& pair) const;
  // Replaces a pair's decisions (what the undo commands do); the shown result follows.
  void setDecisions(const QString& pair, const Decisions& decisions);
  // Clusters of the shown result that a decision of this pair found.
  std::set<int> decidedClusters() const;
  // Decisions of this pair that find no cluster in the current run (kept: a later run, with
  // other parameters, may bring their object back).
  int unmatched() const;

  // Undo commands (owned by the caller, usually pushed onto a QUndoStack). Null when there is
  // nothing to do.
  QUndoCommand* flipCommand(int clusterId);
  QUndoCommand* replaceCommand(const Decisions& decisions, const QString& text);

  // Decisions changed since the last save or export, per pair.
  bool unsaved(const QString& pair) const;
  bool unsaved() const { return unsaved(key_); }
  // The descriptions of the pairs with unsaved decisions.
  QStringList unsavedPairs() const;
  void markSaved() { markSaved(key_); }
  void markSaved(const QString& pair);
  // Writes a pair's decisions (dor::writeHandDecisionsFile) and marks them saved; throws
  // std::runtime_error naming the file.
  void save(const std::string& path) { save(key_, path); }
  void save(const QString& pair, const std::string& path);
  // Saves every pair with unsaved decisions into `folder`, one file a pair named after it;
  // returns the files written.
  QStringList saveUnsaved(const QString& folder);

 signals:
  void shownChanged();
  void decisionsChanged();

 private:
  struct PairState {
    QString description;
    std::string inputA, inputB;  // the frames' sources, named in saved files
    Decisions decisions, saved;
  };
  void rebuild();

  std::map<QString, PairState> pairs_;
  QString key_;
  std::shared_ptr<const dor::PipelineResult> base_, shown_;
  std::vector<int> found_;  // the cluster each current decision found, -1 for none
};

}  // namespace dor::ui
