#include "dor/ui/ClusterPanel.hpp"

#include <QAbstractTableModel>
#include <QComboBox>
#include <QFont>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QSplitter>
#include <QTableView>
#include <QVBoxLayout>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "dor/ui/ClusterDetails.hpp"
#include "dor/ui/ColourMaps.hpp"

namespace dor::ui {

// Rows are clusters, columns the keys of a report.json cluster, the common ones first.
class ClusterModel : public QAbstractTableModel {
 public:
  using QAbstractTableModel::QAbstractTableModel;
  static constexpr int kSortRole = Qt::UserRole;
  static constexpr int kIdRole = Qt::UserRole + 1;
  static constexpr int kDynamicRole = Qt::UserRole + 2;
  static constexpr int kAmbiguousRole = Qt::UserRole + 3;

  void set(const nlohmann::json& clusters, const std::set<int>& overridden) {
    // The why first: the reason right after the id, then the decision.
    std::vector<std::string> keys = {"id", "reason", "decision", "frame", "size", "range", "vacated_share"};
    for (const auto& c : clusters)
      for (const auto& [k, v] : c.items())
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    beginResetModel();
    keys_ = keys;
    rows_.clear();
    for (const auto& c : clusters) {
      Row row;
      row.id = c.value("id", -1);
      row.dynamic = c.value("decision", std::string()) == "dynamic";
      row.ambiguous = c.value("ambiguous", false);
      row.manual = overridden.count(row.id) > 0;
      for (const auto& k : keys_) {
        if (!c.contains(k)) {
          row.text.push_back({});
          row.sort.push_back({});
          continue;
        }
        row.text.push_back(k == "decision" ? decisionText(row) : format(k, c.at(k)));
        row.sort.push_back(sortValue(c.at(k)));
      }
      rows_.push_back(std::move(row));
    }
    endResetModel();
  }

  int rowCount(const QModelIndex& parent = {}) const override {
    return parent.isValid() ? 0 : static_cast<int>(rows_.size());
  }
  int columnCount(const QModelIndex& parent = {}) const override {
    return parent.isValid() ? 0 : static_cast<int>(keys_.size());
  }
  QVariant data(const QModelIndex& index, int role) const override {
    if (!index.isValid()) return {};
    const Row& row = rows_[static_cast<std::size_t>(index.row())];
    const auto col = static_cast<std::size_t>(index.column());
    switch (role) {
      case Qt::DisplayRole:
        return row.text[col];
      case kSortRole:
        return row.sort[col];
      case kIdRole:
        return row.id;
      case kDynamicRole:
        return row.dynamic;
      case kAmbiguousRole:
        return row.ambiguous;
      case Qt::ForegroundRole:
        if (keys_[col] != "decision") return {};
        if (row.ambiguous)
          return QColor(colours::kAmbiguous[0], colours::kAmbiguous[1], colours::kAmbiguous[2]);
        return row.dynamic ? QColor(230, 40, 40) : QColor(60, 140, 60);
      case Qt::FontRole: {
        if (!row.manual) return {};
        QFont f;
        f.setBold(true);
        return f;
      }
      case Qt::ToolTipRole:
        if (row.manual) return QString("decided by hand; Ctrl+Z undoes");
        if (row.ambiguous && keys_[col] == "decision")
          return QString(
                     "Ambiguous: the cues disagreed, or the score lies near zero; put on the %1 side. "
                     "Worth a look (the evidence below).")
              .arg(row.dynamic ? "removed" : "kept");
        return row.text[col];
      case Qt::TextAlignmentRole:
        return row.sort[col].type() == QVariant::Double ? int(Qt::AlignRight | Qt::AlignVCenter)
                                                        : int(Qt::AlignLeft | Qt::AlignVCenter);
    }
    return {};
  }
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
    const std::string& k = keys_[static_cast<std::size_t>(section)];
    if (k == "size") return "points";
    if (k == "range") return "range (m)";
    if (k == "vacated_share") return "vacated";
    QString s = QString::fromStdString(k);
    s.replace('_', ' ');
    return s;
  }
  int rowOf(int id) const {
    for (std::size_t i = 0; i < rows_.size(); ++i)
      if (rows_[i].id == id) return static_cast<int>(i);
    return -1;
  }
  int column(const std::string& key) const {
    const auto it = std::find(keys_.begin(), keys_.end(), key);
    return it == keys_.end() ? -1 : static_cast<int>(it - keys_.begin());
  }
  std::size_t dynamicCount() const {
    return static_cast<std::size_t>(
        std::count_if(rows_.begin(), rows_.end(), [](const Row& r) { return r.dynamic; }));
  }
  std::size_t ambiguousCount() const {
    return static_cast<std::size_t>(
        std::count_if(rows_.begin(), rows_.end(), [](const Row& r) { return r.ambiguous; }));
  }

 private:
  struct Row {
    int id = -1;
    bool dynamic = false, ambiguous = false, manual = false;
    std::vector<QVariant> text, sort;
  };
  // The side it was put on, and whether that was a close call.
  static QString decisionText(const Row& row) {
    const QString side = row.dynamic ? "removed" : "kept";
    return row.ambiguous ? side + ", ambiguous" : side;
  }
  static QVariant format(const std::string& key, const nlohmann::json& v) {
    if (v.is_array()) {
      QStringList parts;
      for (const auto& e : v)
        parts << (e.is_number() ? QString::number(e.get<double>(), 'f', 2)
                                : QString::fromStdString(e.dump()));
      return parts.join(", ");
    }
    if (v.is_string()) {
      const auto s = v.get<std::string>();
      return QString::fromStdString(s);
    }
    if (v.is_number_integer()) return QString::number(v.get<long long>());
    if (v.is_number()) {
      const double d = v.get<double>();
      if (key.find("share") != std::string::npos) return QString::number(100 * d, 'f', 0) + " %";
      return QString::number(d, 'f', 1);
    }
    if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
    return QString::fromStdString(v.dump());
  }
  static QVariant sortValue(const nlohmann::json& v) {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) return QString::fromStdString(v.get<std::string>());
    return QString::fromStdString(v.dump());
  }
  std::vector<std::string> keys_;
  std::vector<Row> rows_;
};

namespace {

class DecisionFilter : public QSortFilterProxyModel {
 public:
  using QSortFilterProxyModel::QSortFilterProxyModel;
  void setShown(ClusterPanel::Shown shown) {
    shown_ = shown;
    invalidateFilter();
  }

 protected:
  bool filterAcceptsRow(int row, const QModelIndex& parent) const override {
    const QModelIndex index = sourceModel()->index(row, 0, parent);
    switch (shown_) {
      case ClusterPanel::Shown::All:
        return true;
      case ClusterPanel::Shown::Removed:
        return index.data(ClusterModel::kDynamicRole).toBool();
      case ClusterPanel::Shown::Kept:
        return !index.data(ClusterModel::kDynamicRole).toBool();
      case ClusterPanel::Shown::Ambiguous:
        return index.data(ClusterModel::kAmbiguousRole).toBool();
    }
    return true;
  }

 private:
  ClusterPanel::Shown shown_ = ClusterPanel::Shown::All;
};

}  // namespace

ClusterPanel::ClusterPanel(QWidget* parent)
    : QWidget(parent),
      model_(new ClusterModel(this)),
      proxy_(new DecisionFilter(this)),
      table_(new QTableView(this)) {
  proxy_->setSourceModel(model_);
  proxy_->setSortRole(ClusterModel::kSortRole);
  table_->setModel(proxy_);
  table_->setSortingEnabled(true);
  table_->sortByColumn(0, Qt::AscendingOrder);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->setVisible(false);
  table_->verticalHeader()->setDefaultSectionSize(20);
  table_->horizontalHeader()->setResizeContentsPrecision(200);
  table_->horizontalHeader()->setStretchLastSection(false);
  table_->setAlternatingRowColors(true);
  table_->setToolTip(
      "Select a cluster to highlight it in every view; double-click or Space flips its decision");

  shown_ = new QComboBox(this);
  shown_->setObjectName("clusterFilter");
  shown_->addItems({"all clusters", "removed", "kept", "ambiguous"});
  shown_->setToolTip(
      "Which clusters the list shows. Ambiguous: the cues disagreed or the score lies near zero "
      "(decision.ambiguity); the decision column names the side each was put on");
  flip_ = new QPushButton("Flip decision", this);
  flip_->setToolTip("Keep a removed cluster or remove a kept one (Space in the table, Ctrl+T)");
  flip_->setEnabled(false);
  summary_ = new QLabel(this);
  summary_->setObjectName("clusterSummary");
  pointInfo_ = new QLabel("Click a point in a view to inspect it.", this);
  pointInfo_->setWordWrap(true);
  pointInfo_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  pointInfo_->setObjectName("pointInfo");

  details_ = new ClusterDetails(this);
  summary_->setWordWrap(true);

  auto* bar = new QHBoxLayout;
  bar->addWidget(shown_);
  bar->addStretch(1);
  bar->addWidget(flip_);
  // The list above, the selected cluster's evidence below: both stay in view.
  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->setObjectName("clusterSplitter");
  splitter->addWidget(table_);
  splitter->addWidget(details_);
  splitter->setChildrenCollapsible(false);
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 2);
  table_->setMinimumHeight(90);
  details_->setMinimumHeight(120);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(summary_);
  layout->addLayout(bar);
  layout->addWidget(splitter, 1);
  layout->addWidget(pointInfo_);

  connect(shown_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int index) { showOnly(static_cast<Shown>(index)); });
  connect(flip_, &QPushButton::clicked, this, [this] {
    if (selected_ >= 0) emit flipRequested(selected_);
  });
  connect(table_, &QTableView::doubleClicked, this, [this](const QModelIndex& index) {
    emit flipRequested(index.data(ClusterModel::kIdRole).toInt());
  });
  connect(table_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& current) {
            const int id = current.isValid() ? current.data(ClusterModel::kIdRole).toInt() : -1;
            flip_->setEnabled(id >= 0);
            if (id == selected_) return;
            selected_ = id;
            if (!silent_) emit clusterSelected(id);
          });
  table_->installEventFilter(this);
}

ClusterPanel::~ClusterPanel() = default;

void ClusterPanel::setClusters(const nlohmann::json& clusters, const std::set<int>& overridden,
                               int selected) {
  silent_ = true;
  model_->set(clusters, overridden);
  int a = 0, b = 0;
  for (const auto& c : clusters) (c.value("frame", std::string()) == "A" ? a : b)++;
  summary_->setText(QString("%1 clusters (A %2, B %3), %4 removed, %5 ambiguous")
                        .arg(a + b)
                        .arg(a)
                        .arg(b)
                        .arg(model_->dynamicCount())
                        .arg(model_->ambiguousCount()));
  // Fitting the columns measures every cell: only when the columns change.
  QStringList columns;
  for (int c = 0; c < model_->columnCount(); ++c)
    columns << model_->headerData(c, Qt::Horizontal, Qt::DisplayRole).toString();
  if (columns != columns_) {
    columns_ = columns;
    table_->resizeColumnsToContents();
    // The reason is long: a readable start in the list, in full in the details and the tooltip.
    const int reason = model_->column("reason");
    if (reason >= 0) table_->setColumnWidth(reason, std::min(table_->columnWidth(reason), 240));
  }
  selected_ = -1;
  selectCluster(selected, false);
  silent_ = false;
}

void ClusterPanel::selectCluster(int id, bool notify) {
  const bool wasSilent = silent_;
  silent_ = true;  // one signal at the end, not the table's
  const int before = selected_;
  const int row = model_->rowOf(id);
  const QModelIndex index = row < 0 ? QModelIndex() : proxy_->mapFromSource(model_->index(row, 0));
  if (index.isValid()) {
    table_->setCurrentIndex(index);
    table_->selectRow(index.row());
    table_->scrollTo(index);
  } else {
    table_->clearSelection();
  }
  // Hidden by the filter or unknown: the selection is still `id` (or none).
  selected_ = row < 0 ? -1 : id;
  flip_->setEnabled(selected_ >= 0);
  if (notify && selected_ != before) emit clusterSelected(selected_);
  silent_ = wasSilent;
}

bool ClusterPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == table_ && event->type() == QEvent::KeyPress &&
      static_cast<QKeyEvent*>(event)->key() == Qt::Key_Space) {
    if (selected_ >= 0) emit flipRequested(selected_);
    return true;
  }
  return QWidget::eventFilter(watched, event);
}

void ClusterPanel::showOnly(Shown shown) {
  if (shown_->currentIndex() != static_cast<int>(shown)) {
    shown_->setCurrentIndex(static_cast<int>(shown));  // comes back here
    return;
  }
  static_cast<DecisionFilter*>(proxy_)->setShown(shown);
  selectCluster(selected_);
}

int ClusterPanel::selectedCluster() const {
  return selected_;
}
int ClusterPanel::rowCount() const {
  return model_->rowCount();
}
void ClusterPanel::setPointInfo(const QString& text) {
  pointInfo_->setText(text.isEmpty() ? QString("Click a point in a view to inspect it.") : text);
}

QString ClusterPanel::pointInfo() const {
  return pointInfo_->text();
}

int ClusterPanel::columnOf(const QString& header) const {
  for (int c = 0; c < model_->columnCount(); ++c)
    if (model_->headerData(c, Qt::Horizontal, Qt::DisplayRole).toString() == header) return c;
  return -1;
}

}  // namespace dor::ui
