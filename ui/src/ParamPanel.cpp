#include "dor/ui/ParamPanel.hpp"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace dor::ui {

namespace {

QString number(double v, int decimals) {
  return QString::number(v, 'f', decimals);
}

}  // namespace

ParamPanel::ParamPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  filter_ = new QLineEdit(this);
  filter_->setObjectName("paramFilter");
  filter_->setPlaceholderText("Filter parameters (Ctrl+F)");
  filter_->setClearButtonEnabled(true);
  filter_->setToolTip("Show only the parameters whose name or help contains this text");
  connect(filter_, &QLineEdit::textChanged, this, [this](const QString& text) { setFilter(text); });
  layout->addWidget(filter_);
  auto* legend =
      new QLabel("<b>bold</b>: differs from the default; greyed: no effect now (its tooltip says why)", this);
  legend->setWordWrap(true);
  legend->setStyleSheet("color: palette(mid);");
  layout->addWidget(legend);
  std::map<std::string, std::pair<QGroupBox*, QFormLayout*>> groups;
  for (const ParamUi& p : paramUiList()) {
    auto it = groups.find(p.group);
    if (it == groups.end()) {
      auto* box = new QGroupBox(QString::fromStdString(groupTitle(p.group)), this);
      auto* form = new QFormLayout(box);
      form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
      // A narrow panel (a small screen) puts long labels above their slider.
      form->setRowWrapPolicy(QFormLayout::WrapLongRows);
      form->setContentsMargins(6, 4, 6, 4);
      layout->addWidget(box);
      groups_.push_back(box);
      it = groups.emplace(p.group, std::make_pair(box, form)).first;
    }
    const QString key = QString::fromStdString(p.key);
    Row& row = rows_[key];
    row.ui = p;
    row.group = it->second.first;
    QFormLayout* form = it->second.second;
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
      row.label = new QLabel(label, this);
      row.label->setToolTip(tip);
      row.field = row.check;
      form->addRow(row.label, row.check);
      continue;
    }
    auto* field = new QWidget(this);
    auto* h = new QHBoxLayout(field);
    h->setContentsMargins(0, 0, 0, 0);
    row.slider = new QSlider(Qt::Horizontal, field);
    row.slider->setObjectName(key);
    row.slider->setRange(0, kSliderTicks);
    row.slider->setToolTip(tip);
    row.slider->setMinimumWidth(80);  // a narrower row goes below its label instead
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
    row.label = new QLabel(label, this);
    row.label->setToolTip(tip);
    row.field = field;
    form->addRow(row.label, field);
  }
  layout->addStretch(1);
  setParams(params_);
}

void ParamPanel::showValue(Row& row, double value) {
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
  showValue(row, value);
  if (value == before) return;
  setParam(params_, row.ui.key, value);
  updateMarks();
  emit paramChanged(QString::fromStdString(row.ui.key), value);
}

// A control that cannot change the result with the other settings is shown disabled, with the
// switch that would bring it back in its tooltip (found by trying each switch the other way).
void ParamPanel::updateMarks() {
  const auto unused = dor::unusedParams(params_);
  const dor::PipelineParams defaults;
  for (auto& [key, row] : rows_) {
    const bool used = std::find(unused.begin(), unused.end(), row.ui.key) == unused.end();
    for (QWidget* w : {static_cast<QWidget*>(row.slider), static_cast<QWidget*>(row.spin),
                       static_cast<QWidget*>(row.check), static_cast<QWidget*>(row.label)})
      if (w) w->setEnabled(used);
    QString tip = QString::fromStdString(row.ui.tooltip);
    if (!used) {
      QStringList switches;
      for (const auto& [otherKey, other] : rows_) {
        if (other.ui.type != ParamInfo::Type::Bool) continue;
        dor::PipelineParams flipped = params_;
        const bool on = getParam(params_, other.ui.key) != 0;
        setParam(flipped, other.ui.key, on ? 0 : 1);
        const auto stillUnused = dor::unusedParams(flipped);
        if (std::find(stillUnused.begin(), stillUnused.end(), row.ui.key) == stillUnused.end())
          switches << QString("'%1' (%2) is %3")
                          .arg(QString::fromStdString(groupTitle(other.ui.group)) + ": " +
                                   QString::fromStdString(other.ui.label),
                               otherKey, on ? "off" : "on");
      }
      tip = QString("No effect with the current settings%1.\n%2")
                .arg(switches.isEmpty() ? QString() : ": used only when " + switches.join(" or "), tip);
    }
    const double value = getParam(params_, row.ui.key), standard = getParam(defaults, row.ui.key);
    const bool differs = value != standard;
    if (differs)
      tip += "\nDefault: " + (row.ui.type == ParamInfo::Type::Bool ? QString(standard != 0 ? "on" : "off")
                                                                   : number(standard, row.ui.decimals));
    for (QWidget* w : {static_cast<QWidget*>(row.slider), static_cast<QWidget*>(row.spin),
                       static_cast<QWidget*>(row.check), static_cast<QWidget*>(row.label)})
      if (w) w->setToolTip(tip);
    QFont font = row.label->font();
    font.setBold(differs);
    row.label->setFont(font);
  }
}

void ParamPanel::setFilter(const QString& text) {
  if (filter_->text() != text) {
    const QSignalBlocker block(filter_);
    filter_->setText(text);
  }
  const QString needle = text.trimmed();
  std::map<QGroupBox*, bool> groupShown;
  for (auto& [key, row] : rows_) {
    const bool match = needle.isEmpty() || key.contains(needle, Qt::CaseInsensitive) ||
                       QString::fromStdString(row.ui.label).contains(needle, Qt::CaseInsensitive) ||
                       QString::fromStdString(row.ui.tooltip).contains(needle, Qt::CaseInsensitive) ||
                       QString::fromStdString(groupTitle(row.ui.group)).contains(needle, Qt::CaseInsensitive);
    row.label->setVisible(match);
    row.field->setVisible(match);
    groupShown[row.group] |= match;
  }
  for (QGroupBox* box : groups_) box->setVisible(groupShown[box]);
}

bool ParamPanel::isShown(const QString& key) const {
  const auto it = rows_.find(key);
  return it != rows_.end() && !it->second.field->isHidden() && !it->second.group->isHidden();
}

bool ParamPanel::differsFromDefault(const QString& key) const {
  return getParam(params_, key.toStdString()) != getParam(dor::PipelineParams{}, key.toStdString());
}

QLabel* ParamPanel::label(const QString& key) const {
  const auto it = rows_.find(key);
  return it == rows_.end() ? nullptr : it->second.label;
}

void ParamPanel::setParams(const dor::PipelineParams& params) {
  params_ = params;
  for (auto& [key, row] : rows_) showValue(row, getParam(params_, row.ui.key));
  updateMarks();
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
