#include "dor/ui/InputPanel.hpp"

#include <QComboBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QListWidget>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "dor/core/Pipeline.hpp"
#include "dor/ui/GroundTruth.hpp"

namespace dor::ui {
namespace {

using Align = dor::InputSpec::Align;

struct Choice {
  Align align;
  const char* text;
  const char* tip;
};
constexpr Choice kChoices[] = {
    {Align::Auto, "auto: given, else register",
     "The given transform; registration when none is given (--align auto)"},
    {Align::Off, "given",
     "The given transform (pose file, sequence poses, IMU, PCD VIEWPOINTs) as it is (--align off)"},
    {Align::Refine, "refine", "The given transform refined by registering B to A (--align refine)"},
    {Align::Register, "register",
     "Registration of B to A from identity; the given transform is ignored (--align register)"},
    {Align::Identity, "off (identity)", "Identity: a stationary sensor (--align identity)"},
};

QLabel* wrapping(QWidget* parent, const char* name) {
  auto* label = new QLabel(parent);
  label->setObjectName(name);
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

QString scoreLine(const char* frame, const dor::Evaluation& e) {
  return QString("%1: SA %2  DA %3  AA %4  IoU %5")
      .arg(frame)
      .arg(e.sa, 0, 'f', 1)
      .arg(e.da, 0, 'f', 1)
      .arg(e.aa, 0, 'f', 1)
      .arg(e.iou, 0, 'f', 1);
}

}  // namespace

QString InputPanel::alignName(Align align) {
  switch (align) {
    case Align::Auto:
      return "auto";
    case Align::Off:
      return "given";
    case Align::Refine:
      return "refine";
    case Align::Register:
      return "register";
    case Align::Identity:
      return "off";
  }
  return "?";
}

InputPanel::InputPanel(QWidget* parent)
    : QWidget(parent),
      align_(new QComboBox(this)),
      transform_(wrapping(this, "transformInfo")),
      shift_(wrapping(this, "backgroundShift")),
      sampling_(wrapping(this, "samplingInfo")),
      truth_(wrapping(this, "truthInfo")),
      score_(wrapping(this, "truthScore")),
      warnings_(new QListWidget(this)) {
  align_->setObjectName("alignBox");
  for (const auto& c : kChoices) {
    align_->addItem(c.text, static_cast<int>(c.align));
    align_->setItemData(align_->count() - 1, c.tip, Qt::ToolTipRole);
  }
  align_->setToolTip("How the B-to-A transform is found; the pair is loaded again with the choice");
  connect(align_, qOverload<int>(&QComboBox::activated), this, [this](int) { emit alignChosen(align()); });
  warnings_->setObjectName("warningList");
  warnings_->setWordWrap(true);
  warnings_->setAlternatingRowColors(true);
  warnings_->setToolTip("Warnings of the input and of the last run, in full");

  auto* form = new QFormLayout;
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  form->addRow("alignment", align_);
  form->addRow("B to A", transform_);
  form->addRow("background", shift_);
  form->addRow("sampling", sampling_);
  sampling_->setToolTip(
      "Each frame's angular sampling as the run used it: the step between columns and the beams (or the "
      "spacing of its rows). It sizes the range image of the visibility evidence and the distance within "
      "which a tracked point aligns. Estimated from each frame's points unless "
      "change.visibility.image_azimuth_deg / image_elevation_deg give it; report.json has the same.");
  form->addRow("truth", truth_);
  form->addRow("score", score_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(form);
  layout->addWidget(new QLabel("Warnings", this));
  layout->addWidget(warnings_, 1);
  showPair(nullptr, nullptr);
  setWarnings({});
}

void InputPanel::setAlign(Align align, bool available) {
  const QSignalBlocker block(align_);
  align_->setCurrentIndex(align_->findData(static_cast<int>(align)));
  align_->setEnabled(available);
  if (!available) align_->setToolTip("The demo scene comes with its true motion: nothing to align");
}

Align InputPanel::align() const {
  return static_cast<Align>(align_->currentData().toInt());
}

void InputPanel::showPair(const dor::FramePair* pair, const GroundTruth* truth) {
  if (!pair) {
    transform_->setText("no pair open");
    shift_->clear();
  } else {
    const auto& how = pair->transform;
    QString text = QString::fromStdString(how.source.empty() ? std::string("given") : how.source);
    if (how.registered)
      text += QString("; fitness %1, residual %2 m").arg(how.fitness, 0, 'f', 2).arg(how.rmse, 0, 'f', 3);
    const Eigen::Vector3d t = pair->b_to_a.topRightCorner<3, 1>();
    text += QString("; translation %1 m").arg(t.norm(), 0, 'f', 2);
    transform_->setText(text);
    shift_->setText("after the first run");
  }
  sampling_->setText(pair ? "after the first run" : "");
  if (!truth || !truth->any()) {
    truth_->setText("none (a sequence's labels/ or a SemanticKITTI .label file)");
  } else {
    QStringList parts;
    if (!truth->source_a.empty())
      parts << "A: " + QFileInfo(QString::fromStdString(truth->source_a)).fileName();
    if (!truth->source_b.empty())
      parts << "B: " + QFileInfo(QString::fromStdString(truth->source_b)).fileName();
    truth_->setText(parts.join(", "));
  }
  score_->setText(truth && truth->any() ? "after the first run" : "");
}

void InputPanel::showResult(const dor::PipelineResult* result) {
  if (!result) return;
  shift_->setText(QString("appears to move %1 m between the frames (should be near 0)")
                      .arg(result->background_shift.norm(), 0, 'f', 2));
  sampling_->setText(QString("A: %1\nB: %2")
                         .arg(resolutionText(result->resolution[0]), resolutionText(result->resolution[1])));
}

void InputPanel::showScore(const TruthScore& score) {
  QStringList lines;
  if (score.a) lines << scoreLine("A", *score.a);
  if (score.b) lines << scoreLine("B", *score.b);
  score_->setText(lines.join("\n"));
}

void InputPanel::setWarnings(const QStringList& warnings) {
  warnings_->clear();
  if (warnings.isEmpty()) {
    warnings_->addItem("none");
    return;
  }
  for (const QString& w : warnings) {
    // The command line's advice, as this window takes it.
    const QString here = w.contains("--align") ? "\n(in this window: the alignment box above)" : QString();
    auto* item = new QListWidgetItem(w + here, warnings_);
    item->setToolTip(w);
  }
}

QString InputPanel::transformText() const {
  return transform_->text();
}

QString InputPanel::samplingText() const {
  return sampling_->text();
}

QString resolutionText(const dor::ScanResolution& r) {
  constexpr double kDeg = 180 / M_PI;
  const QString rows = r.beams.empty() ? QString("rows %1° apart").arg(r.elevation_rad * kDeg, 0, 'f', 2)
                                       : QString("%1 beams").arg(r.beams.size());
  return QString("azimuth %1°, %2 (%3)")
      .arg(r.azimuth_rad * kDeg, 0, 'f', 3)
      .arg(rows, QString::fromStdString(r.source));
}

QString InputPanel::scoreText() const {
  return score_->text();
}

}  // namespace dor::ui
