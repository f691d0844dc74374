#pragma once

#include <QStringList>
#include <QWidget>

#include "dor/core/Inputs.hpp"
#include "dor/core/ScanResolution.hpp"

class QComboBox;
class QLabel;
class QListWidget;

namespace dor {
struct FramePair;
struct PipelineResult;
}  // namespace dor

namespace dor::ui {

struct GroundTruth;
struct TruthScore;

// Where the shown pair comes from and how far to trust it: the B-to-A alignment (the choice,
// its source, the registration's fitness and residual, the background's apparent shift), each
// frame's angular sampling as the run used it, the ground truth and its score, and every
// warning in full.
class InputPanel : public QWidget {
  Q_OBJECT
 public:
  explicit InputPanel(QWidget* parent = nullptr);

  // The choice shown, without emitting alignChosen; `available` is false for inputs that
  // cannot be re-aligned (the demo scene, built with its true motion).
  void setAlign(dor::InputSpec::Align align, bool available);
  dor::InputSpec::Align align() const;
  void showPair(const dor::FramePair* pair, const GroundTruth* truth);
  void showResult(const dor::PipelineResult* result);
  void showScore(const TruthScore& score);
  void setWarnings(const QStringList& warnings);

  QComboBox* alignBox() const { return align_; }
  QListWidget* warningList() const { return warnings_; }
  QString transformText() const;
  QString samplingText() const;
  QString scoreText() const;

  // "off", "given", "refine", "register", "auto", as the alignment box and --align name them.
  static QString alignName(dor::InputSpec::Align align);

 signals:
  void alignChosen(dor::InputSpec::Align align);

 private:
  QComboBox* align_;
  QLabel* transform_;
  QLabel* shift_;
  QLabel* sampling_;
  QLabel* truth_;
  QLabel* score_;
  QListWidget* warnings_;
};

// "azimuth 0.17°, 64 beams (estimated from the data)": a frame's sampling, as report.json's
// "resolution" gives it.
QString resolutionText(const dor::ScanResolution& resolution);

}  // namespace dor::ui
