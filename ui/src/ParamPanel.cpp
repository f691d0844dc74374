#include "dor/ui/ParamPanel.hpp"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace dor::ui {

ParamPanel::ParamPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  std::map<std::string, QFormLayout*> groups;
  for (const ParamUi& p : paramUiList()) {
    auto it = groups.find(p.group);
    if (it == groups.end()) {
      auto* box = new QGroupBox(QString::fromStdString(groupTitle(p.group)), this);
      auto* form = new QFormLayout(box);
      form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
      form->setContentsMargins(6, 4, 6, 4);
      layout->addWidget(box);
      it = groups.emplace(p.group, form).first;
    }
    const QString key = QString::fromStdString(p.key);
    Row& row = rows_[key];
    row.ui = p;
    QString label = QString::fromStdString(p.label);
    if (!p.unit.empty() && p.type != ParamInfo::Type::Bool)
      label += QString(" (%1)").arg(QString::fromStdString(p.unit));
    const QString tip = QString::fromStdString(p.tooltip);
    if (p.type == ParamInfo::Type::Bool) {
      row.check = new QCheckBox(this);
      row.check->setObjectName(key);
      row.check->setToolTip(tip);
      connect(row.check, &QCheckBox::toggled, this,
              [this, key](bool on) { changed(rows_[key], on ? 1 : 0); });
      auto* l = new QLabel(label, this);
      l->setToolTip(tip);
      it->second->addRow(l, row.check);
      continue;
    }
    auto* field = new QWidget(this);
    auto* h = new QHBoxLayout(field);
    h->setContentsMargins(0, 0, 0, 0);
    row.slider = new QSlider(Qt::Horizontal, field);
    row.slider->setObjectName(key);
    row.slider->setRange(0, kSliderTicks);
    row.slider->setToolTip(tip);
    row.spin = new QDoubleSpinBox(field);
    row.spin->setObjectName(key + ".spin");
    row.spin->setDecimals(p.decimals);
    row.spin->setRange(p.validMin, p.validMax);
    row.spin->setSingleStep(p.step);
    row.spin->setKeyboardTracking(false);
    row.spin->setAccelerated(true);
    row.spin->setToolTip(tip);
    row.spin->setMinimumWidth(72);
    h->addWidget(row.slider, 1);
    h->addWidget(row.spin);
    connect(row.slider, &QSlider::valueChanged, this, [this, key](int position) {
      Row& r = rows_[key];
      changed(r, sliderValue(r.ui, position, kSliderTicks));
    });
    connect(row.spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, key](double v) { changed(rows_[key], v); });
    auto* l = new QLabel(label, this);
    l->setToolTip(tip);
    it->second->addRow(l, field);
  }
  layout->addStretch(1);
  setParams(params_);
}

void ParamPanel::show(Row& row, double value) {
  if (row.check) {
    const QSignalBlocker block(row.check);
    row.check->setChecked(value != 0);
    return;
  }
  const QSignalBlocker blockSpin(row.spin), blockSlider(row.slider);
  row.spin->setValue(value);
  row.slider->setValue(sliderPosition(row.ui, value, kSliderTicks));
}

void ParamPanel::changed(Row& row, double value) {
  if (row.ui.type != ParamInfo::Type::Double) value = std::round(value);
  const double before = getParam(params_, row.ui.key);
  show(row, value);
  if (value == before) return;
  setParam(params_, row.ui.key, value);
  greyOutUnused();
  emit paramChanged(QString::fromStdString(row.ui.key), value);
}

// A control that cannot change the result with the other settings is shown disabled.
void ParamPanel::greyOutUnused() {
  const auto unused = dor::unusedParams(params_);
  for (auto& [key, row] : rows_) {
    const bool used = std::find(unused.begin(), unused.end(), row.ui.key) == unused.end();
    for (QWidget* w : {static_cast<QWidget*>(row.slider), static_cast<QWidget*>(row.spin),
                       static_cast<QWidget*>(row.check)})
      if (w) w->setEnabled(used);
  }
}

void ParamPanel::setParams(const dor::PipelineParams& params) {
  params_ = params;
  for (auto& [key, row] : rows_) show(row, getParam(params_, row.ui.key));
  greyOutUnused();
  showProblems({});
}

void ParamPanel::setValue(const QString& key, double value) {
  const auto it = rows_.find(key);
  if (it == rows_.end()) throw std::invalid_argument("unknown parameter '" + key.toStdString() + "'");
  changed(it->second, value);
}

double ParamPanel::value(const QString& key) const {
  return getParam(params_, key.toStdString());
}

QSlider* ParamPanel::slider(const QString& key) const {
  const auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->second.slider;
}

QDoubleSpinBox* ParamPanel::spinBox(const QString& key) const {
  const auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->second.spin;
}

QCheckBox* ParamPanel::checkBox(const QString& key) const {
  const auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->second.check;
}

void ParamPanel::showProblems(const std::vector<std::string>& problems) {
  for (auto& [key, row] : rows_) {
    bool bad = false;
    for (const auto& p : problems) bad |= p.find(row.ui.key) != std::string::npos;
    QWidget* w = row.spin ? static_cast<QWidget*>(row.spin) : row.check;
    w->setStyleSheet(bad ? "background: #a03030; color: white;" : "");
  }
}

}  // namespace dor::ui
