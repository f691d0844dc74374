#pragma once

#include <QString>
#include <QWidget>
#include <vector>

class QLabel;
class QTableWidget;

namespace dor {
struct Cluster;
struct PipelineParams;
}  // namespace dor

namespace dor::ui {

// One line of a cluster's evidence: the cue, its value, and what the decision makes of it.
struct EvidenceRow {
  QString cue, value, note;
};

// The selected cluster's evidence, cue by cue, with the thresholds the decision compares them
// to (from `params`). The decision and its reason are in the heading (evidenceHeading).
std::vector<EvidenceRow> evidenceRows(const dor::Cluster& cluster, const dor::PipelineParams& params);
QString evidenceHeading(const dor::Cluster& cluster, bool byHand);

// The details pane under the cluster list: always visible, it shows why the selected cluster
// was removed or kept.
class ClusterDetails : public QWidget {
  Q_OBJECT
 public:
  explicit ClusterDetails(QWidget* parent = nullptr);
  // Null clears the pane.
  void showCluster(const dor::Cluster* cluster, const dor::PipelineParams& params, bool byHand);
  QString heading() const;
  QTableWidget* table() const { return table_; }
  QLabel* headingLabel() const { return heading_; }

 private:
  QLabel* heading_;
  QTableWidget* table_;
};

}  // namespace dor::ui
