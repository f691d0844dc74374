#pragma once

#include <QStringList>
#include <QWidget>
#include <nlohmann/json_fwd.hpp>
#include <set>

class QComboBox;
class QLabel;
class QPushButton;
class QSortFilterProxyModel;
class QTableView;

namespace dor::ui {

class ClusterDetails;
class ClusterModel;

// The clusters of both frames in a sortable table, the selected one's evidence below it. The
// columns come from the clusters of report.json (dor::makeReport), the reason first after the
// id, so per-cluster fields the core gains appear as new columns.
class ClusterPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ClusterPanel(QWidget* parent = nullptr);
  ~ClusterPanel() override;

  // `clusters`: the "clusters" array of dor::makeReport; `overridden`: ids decided by hand;
  // `selected`: the cluster to show selected (-1: none). Emits nothing.
  void setClusters(const nlohmann::json& clusters, const std::set<int>& overridden, int selected);
  // Which rows the list shows (the filter box above it).
  enum class Shown { All, Removed, Kept, Ambiguous };
  void showOnly(Shown shown);
  // -1 clears the selection. Emits clusterSelected unless `notify` is off.
  void selectCluster(int id, bool notify = true);
  int selectedCluster() const;
  int rowCount() const;
  QTableView* table() const { return table_; }
  // The selected cluster's evidence, under the list.
  ClusterDetails* details() const { return details_; }
  // Empty: the hint to click a point.
  void setPointInfo(const QString& text);
  QString pointInfo() const;
  // The column under this header, -1 when there is none.
  int columnOf(const QString& header) const;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 signals:
  void clusterSelected(int id);  // -1: none
  void flipRequested(int id);

 private:
  ClusterModel* model_;
  QSortFilterProxyModel* proxy_;
  QTableView* table_;
  QComboBox* shown_;
  QPushButton* flip_;
  QLabel* summary_;
  QLabel* pointInfo_;
  ClusterDetails* details_;
  QStringList columns_;
  int selected_ = -1;
  bool silent_ = false;
};

}  // namespace dor::ui
