#pragma once

#include <QString>
#include <QWidget>
#include <map>

#include "dor/core/Params.hpp"
#include "dor/ui/ParamTable.hpp"

class QAbstractButton;
class QCheckBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QLineEdit;
class QSlider;

namespace dor::ui {

// A slider and a spin box (a check box for switches) per pipeline parameter, in one group per
// stage. Built from dor::paramInfos() through the UI table, so parameters the core gains show
// up without changes here. A filter box narrows the list; values that differ from the defaults
// are marked; a parameter without effect is greyed out and says why.
class ParamPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kSliderTicks = 1000;
  explicit ParamPanel(QWidget* parent = nullptr);

  // Shows these values without emitting paramChanged.
  void setParams(const dor::PipelineParams& params);
  const dor::PipelineParams& params() const { return params_; }
  // As if the user had typed the value: updates the controls and emits paramChanged.
  void setValue(const QString& key, double value);
  double value(const QString& key) const;

  QSlider* slider(const QString& key) const;
  QDoubleSpinBox* spinBox(const QString& key) const;
  QCheckBox* checkBox(const QString& key) const;
  // Marks the parameters a validation message names.
  void showProblems(const std::vector<std::string>& problems);

  // Shows only the parameters whose key, label or help contains `text` (case-insensitive).
  void setFilter(const QString& text);
  QLineEdit* filterBox() const { return filter_; }
  bool isShown(const QString& key) const;
  // Whether the value differs from the default (the label is marked).
  bool differsFromDefault(const QString& key) const;
  QLabel* label(const QString& key) const;

 signals:
  void paramChanged(const QString& key, double value);

 private:
  struct Row {
    ParamUi ui;
    QLabel* label = nullptr;
    QWidget* field = nullptr;
    QGroupBox* group = nullptr;
    QSlider* slider = nullptr;
    QDoubleSpinBox* spin = nullptr;
    QCheckBox* check = nullptr;
  };
  void showValue(Row& row, double value);
  void changed(Row& row, double value);
  // Greys out what has no effect and marks what differs from the defaults.
  void updateMarks();

  std::map<QString, Row> rows_;
  std::vector<QGroupBox*> groups_;
  QLineEdit* filter_ = nullptr;
  dor::PipelineParams params_;
};

}  // namespace dor::ui
