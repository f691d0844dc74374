#include "dor/ui/HandDecisionModel.hpp"

#include <QRegularExpression>
#include <QUndoCommand>
#include <algorithm>

#include "dor/core/Pipeline.hpp"

namespace dor::ui {
namespace {

// One pair's decisions before and after a change.
class DecisionsCommand : public QUndoCommand {
 public:
  DecisionsCommand(HandDecisionModel* model, QString pair, HandDecisionModel::Decisions before,
                   HandDecisionModel::Decisions after, const QString& text)
      : QUndoCommand(text),
        model_(model),
        pair_(std::move(pair)),
        before_(std::move(before)),
        after_(std::move(after)) {}
  void redo() override { model_->setDecisions(pair_, after_); }
  void undo() override { model_->setDecisions(pair_, before_); }

 private:
  HandDecisionModel* model_;
  QString pair_;
  HandDecisionModel::Decisions before_, after_;
};

const dor::Cluster* clusterById(const dor::PipelineResult& result, int id) {
  const auto it = std::find_if(result.clusters.begin(), result.clusters.end(),
                               [&](const dor::Cluster& c) { return c.id == id; });
  return it == result.clusters.end() ? nullptr : &*it;
}

}  // namespace

HandDecisionModel::HandDecisionModel(QObject* parent) : QObject(parent) {}
HandDecisionModel::~HandDecisionModel() = default;

void HandDecisionModel::setPair(const QString& key, const QString& description, const dor::FramePair* pair) {
  key_ = key;
  auto& state = pairs_[key];
  state.description = description;
  if (pair) {
    state.inputA = pair->a.source;
    state.inputB = pair->b.source;
  }
  base_.reset();
  shown_.reset();
  found_.clear();
  emit decisionsChanged();
  emit shownChanged();
}

void HandDecisionModel::setBase(std::shared_ptr<const dor::PipelineResult> base) {
  base_ = std::move(base);
  rebuild();
}

const HandDecisionModel::Decisions& HandDecisionModel::decisions(const QString& pair) const {
  static const Decisions none;
  const auto it = pairs_.find(pair);
  return it == pairs_.end() ? none : it->second.decisions;
}

void HandDecisionModel::setDecisions(const QString& pair, const Decisions& decisions) {
  pairs_[pair].decisions = decisions;
  emit decisionsChanged();
  if (pair == key_) rebuild();
}

void HandDecisionModel::rebuild() {
  if (!base_) {
    shown_.reset();
    found_.clear();
    emit shownChanged();
    return;
  }
  auto shown = std::make_shared<dor::PipelineResult>(*base_);
  found_ = dor::applyHandDecisions(*shown, decisions());
  shown_ = std::move(shown);
  emit shownChanged();
}

std::set<int> HandDecisionModel::decidedClusters() const {
  std::set<int> ids;
  for (int id : found_)
    if (id >= 0) ids.insert(id);
  return ids;
}

int HandDecisionModel::unmatched() const {
  return static_cast<int>(std::count(found_.begin(), found_.end(), -1));
}

QUndoCommand* HandDecisionModel::flipCommand(int clusterId) {
  if (!base_ || !shown_) return nullptr;
  const dor::Cluster* now = clusterById(*shown_, clusterId);
  const dor::Cluster* ran = clusterById(*base_, clusterId);
  if (!now || !ran) return nullptr;
  const bool dynamic = !now->dynamic;
  Decisions after;
  for (std::size_t k = 0; k < decisions().size(); ++k)
    if (found_[k] != clusterId) after.push_back(decisions()[k]);
  // Back to what the pipeline decided needs no decision of its own, unless the cluster is a
  // part whose owner's decision would otherwise carry it along.
  if (dynamic != ran->dynamic || ran->part_of >= 0) after.push_back(dor::handDecisionFor(*ran, dynamic));
  const QString text = QString("%1 cluster %2").arg(dynamic ? "remove" : "keep").arg(clusterId);
  return new DecisionsCommand(this, key_, decisions(), std::move(after), text);
}

QUndoCommand* HandDecisionModel::replaceCommand(const Decisions& decisions, const QString& text) {
  if (decisions == this->decisions()) return nullptr;
  return new DecisionsCommand(this, key_, this->decisions(), decisions, text);
}

bool HandDecisionModel::unsaved(const QString& pair) const {
  const auto it = pairs_.find(pair);
  return it != pairs_.end() && it->second.decisions != it->second.saved;
}

QStringList HandDecisionModel::unsavedPairs() const {
  QStringList list;
  for (const auto& [key, state] : pairs_)
    if (state.decisions != state.saved) list << state.description;
  return list;
}

void HandDecisionModel::markSaved(const QString& pair) {
  auto& state = pairs_[pair];
  state.saved = state.decisions;
  emit decisionsChanged();
}

void HandDecisionModel::save(const QString& pair, const std::string& path) {
  const auto it = pairs_.find(pair);
  if (it == pairs_.end()) throw std::runtime_error(path + ": no such pair was open");
  dor::writeHandDecisionsFile(path, it->second.decisions, it->second.inputA, it->second.inputB);
  markSaved(pair);
}

QStringList HandDecisionModel::saveUnsaved(const QString& folder) {
  QStringList written;
  for (auto& [key, state] : pairs_) {
    if (state.decisions == state.saved) continue;
    QString name = state.description;
    name.replace(QRegularExpression("[^A-Za-z0-9_.-]+"), "_");
    const QString path = folder + "/" + name + ".overrides.json";
    save(key, path.toStdString());
    written << path;
  }
  return written;
}

}  // namespace dor::ui
