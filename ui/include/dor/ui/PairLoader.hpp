#pragma once

#include <QObject>
#include <QString>
#include <QStringList>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "dor/core/Inputs.hpp"
#include "dor/ui/DatasetInputs.hpp"
#include "dor/ui/GroundTruth.hpp"

namespace dor {
struct FramePair;
}

namespace dor::ui {

// A pair as the window shows it.
struct LoadedPair {
  std::shared_ptr<const dor::FramePair> pair;
  std::shared_ptr<const GroundTruth> truth;  // never null
  QString description;                       // "00 pair 0 1", "a.pcd + b.pcd"
  // Identifies the pair's frames (the hand decisions are kept per pair): their sources.
  QString key;
  bool stepped = false;  // reached by stepping through a sequence (not opened anew)
};

// Loads frame pairs in the background from one input description (dor::InputSpec, as `dor run`
// and `dor-gui --headless` take it, every option honoured) and steps through a sequence: next,
// previous, the gap between A and B. A newer request replaces one still loading.
class PairLoader : public QObject {
  Q_OBJECT
 public:
  explicit PairLoader(QObject* parent = nullptr);
  ~PairLoader() override;

  // `labelsA`/`labelsB`: ground truth files; without them a sequence's labels/ are used.
  void open(const dor::InputSpec& spec, const QString& labelsA = {}, const QString& labelsB = {});
  // A sequence folder from scan `indexA` with `gap` (0: the current gap), shrunk to what the
  // sequence allows.
  void openSequence(const QString& dir, std::size_t indexA, int gap = 0);
  // A bag's scans, the same way; the bag is read in the background too.
  void openBag(const BagChoice& bag, std::size_t indexA, int gap = 0);
  void openDemo();
  // The same input again with another alignment (the window's alignment choice).
  void setAlign(dor::InputSpec::Align align);
  dor::InputSpec::Align align() const { return spec_.align; }
  // The registration's parameters for the loads that follow (the window's align.* group).
  void setAlignParams(const dor::AlignParams& params) { alignParams_ = params; }
  // The shown input loaded again (new registration parameters).
  void reload() { setAlign(align()); }

  // Sequence stepping; each returns false (and loads nothing) when there is no such pair. A
  // step keeps every option of the input but those that describe the first pair alone (the
  // pose file, the frame times, label files given by hand).
  bool next();
  bool previous();
  // Without a sequence the gap is kept for the next one opened (and false returned).
  bool setGap(int gap);
  int gap() const { return gap_; }
  // The largest gap the open sequence allows (scans - 1), 0 without a sequence.
  int maxGap() const;
  // The sequence stepped through (a KITTI folder or a bag), null for a pair of files.
  const std::shared_ptr<const dor::ScanSequence>& sequence() const { return sequence_; }
  // The bag and topics shown, when it was opened as one (openBag).
  const std::optional<BagChoice>& bag() const { return bag_; }
  std::size_t index() const { return index_; }
  // The description of what is loaded (or loading) now.
  const dor::InputSpec& spec() const { return spec_; }
  bool isDemo() const { return demo_; }
  bool busy() const { return busy_; }

 signals:
  void loaded(const dor::ui::LoadedPair& pair);
  void failed(const QString& message);
  void busyChanged(bool busy);

 private:
  void start(bool stepped, bool fitGap = false);
  void stepTo(std::size_t index, int gap);

  // What is shown (the last pair loaded) ...
  dor::InputSpec spec_;
  QString labelsA_, labelsB_;
  std::shared_ptr<const dor::ScanSequence> sequence_;
  std::optional<BagChoice> bag_;
  std::size_t index_ = 0;
  int gap_ = 1;
  bool demo_ = false;
  // ... and the newest request, loading while busy_.
  dor::InputSpec pendingSpec_;
  QString pendingLabelsA_, pendingLabelsB_;
  std::optional<BagChoice> pendingBag_;  // opened unless pendingSpec_ has the sequence already
  bool pendingDemo_ = false;
  dor::AlignParams alignParams_;
  bool busy_ = false;
  std::uint64_t serial_ = 0;
};

}  // namespace dor::ui
