#include "dor/ui/ClusterDetails.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "dor/core/Pipeline.hpp"

namespace dor::ui {
namespace {

QString percent(double share) {
  return QString::number(100 * share, 'f', 0) + " %";
}

QString metres(double v, int decimals = 2) {
  return QString::number(v, 'f', decimals) + " m";
}

}  // namespace

std::vector<EvidenceRow> evidenceRows(const dor::Cluster& c, const dor::PipelineParams& params) {
  const auto& evidence = params.decision.evidence;
  const auto& motion = params.decision.motion;
  std::vector<EvidenceRow> rows;
  QString points = QString::number(c.indices.size());
  if (!c.taken_along.empty()) points += QString(" + %1 taken along").arg(c.taken_along.size());
  rows.push_back({"points", points,
                  c.part_of >= 0 ? QString("a part taken in cluster %1's shadow").arg(c.part_of)
                                 : QString("never removed below %1").arg(evidence.min_cluster_points)});
  // The decision's own breakdown first: the score and each cue's vote, weight and why.
  rows.push_back(
      {"score", QString::number(c.score, 'f', 2) + (c.ambiguous ? " (ambiguous)" : ""),
       QString::fromStdString(c.rule) +
           QString("; removed above 0, ambiguous within %1 of it").arg(params.decision.ambiguity)});
  for (const auto& cue : c.cues)
    rows.push_back({QString::fromStdString(cue.name) + " cue",
                    QString("%1 (vote %2 x weight %3)")
                        .arg(cue.score(), 0, 'f', 2)
                        .arg(cue.vote, 0, 'f', 2)
                        .arg(cue.weight, 0, 'f', 2),
                    QString::fromStdString(cue.text)});
  rows.push_back({"range", metres(c.range, 1), "from A's sensor"});
  const int matched = c.observed - c.vacated;
  rows.push_back(
      {"observed",
       QString("%1 (%2 matched + %3 vacated)").arg(percent(c.observed_share)).arg(matched).arg(c.vacated),
       "removed only from " + percent(evidence.min_observed_share)});
  rows.push_back({"vacated", percent(c.vacated_share),
                  "of the observed; removed from " + percent(evidence.vacated_share)});
  rows.push_back({"not judged", QString("%1 occluded, %2 unobserved").arg(c.occluded).arg(c.unobserved),
                  "hidden in, or outside, the other frame's view"});
  rows.push_back(
      {"tracked to", c.match >= 0 ? QString("cluster %1").arg(c.match) : QString("not tracked"), ""});
  if (c.match >= 0) {
    const auto& v = c.displacement;
    rows.push_back({"displacement",
                    QString("%1 (%2, %3, %4)")
                        .arg(metres(v.norm()))
                        .arg(v.x(), 0, 'f', 2)
                        .arg(v.y(), 0, 'f', 2)
                        .arg(v.z(), 0, 'f', 2),
                    "against the static background's shift"});
    rows.push_back(
        {"speed", QString::number(c.speed, 'f', 2) + " m/s",
         motion.enabled ? QString("moves from %1 m/s").arg(motion.moving_speed) : QString("motion cue off")});
    rows.push_back(
        {"aligned", percent(c.aligned_share), "motion counts from " + percent(motion.min_aligned_share)});
  }
  rows.push_back({"motion class", dor::motionClassName(c.motion),
                  QString("stationary below %1 m/s, fast from %2 m/s")
                      .arg(motion.stationary_speed)
                      .arg(motion.fast_speed)});
  return rows;
}

QString evidenceHeading(const dor::Cluster& c, bool byHand) {
  return QString("<b>Cluster %1</b> (frame %2): <b>%3</b>%4 &mdash; %5")
      .arg(c.id)
      .arg(c.frame == 0 ? "A" : "B")
      .arg(c.dynamic ? "removed" : "kept")
      .arg(byHand ? " by hand" : "")
      .arg(QString::fromStdString(c.reason).toHtmlEscaped());
}

ClusterDetails::ClusterDetails(QWidget* parent)
    : QWidget(parent), heading_(new QLabel(this)), table_(new QTableWidget(0, 3, this)) {
  setObjectName("clusterDetails");
  heading_->setObjectName("clusterReason");
  heading_->setWordWrap(true);
  heading_->setTextFormat(Qt::RichText);
  heading_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  table_->setHorizontalHeaderLabels({"cue", "value", "rule"});
  table_->verticalHeader()->setVisible(false);
  table_->verticalHeader()->setDefaultSectionSize(20);
  // Value and rule share the width and wrap, so that both stay in view in a narrow panel.
  table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(2, QHeaderView::Stretch);
  table_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionMode(QAbstractItemView::NoSelection);
  table_->setWordWrap(true);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(heading_);
  layout->addWidget(table_, 1);
  showCluster(nullptr, {}, false);
}

void ClusterDetails::showCluster(const dor::Cluster* cluster, const dor::PipelineParams& params,
                                 bool byHand) {
  if (!cluster) {
    heading_->setText(
        "Select a cluster (in the list or by clicking a point) to see why it was removed or kept.");
    table_->setRowCount(0);
    return;
  }
  heading_->setText(evidenceHeading(*cluster, byHand));
  const auto rows = evidenceRows(*cluster, params);
  table_->setRowCount(static_cast<int>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int row = static_cast<int>(r);
    const QString cells[3] = {rows[r].cue, rows[r].value, rows[r].note};
    for (int col = 0; col < 3; ++col) {
      auto* item = new QTableWidgetItem(cells[col]);
      item->setToolTip(cells[col]);
      table_->setItem(row, col, item);
    }
  }
}

QString ClusterDetails::heading() const {
  return heading_->text();
}

}  // namespace dor::ui
