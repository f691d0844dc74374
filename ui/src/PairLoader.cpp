#include "dor/ui/PairLoader.hpp"

#include <QFileInfo>
#include <QFutureWatcher>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <stdexcept>

#include "dor/ui/DemoScene.hpp"

namespace dor::ui {
namespace {

struct Outcome {
  LoadedPair loaded;
  dor::InputSpec spec;  // as loaded (a fitted gap, the bag's sequence)
  std::shared_ptr<const dor::ScanSequence> sequence;
  QString error;
};

QString describe(const dor::InputSpec& spec, const dor::ScanSequence* sequence) {
  if (sequence)
    return QString("%1 pair %2 %3")
        .arg(QFileInfo(QString::fromStdString(spec.kitti.empty() ? sequence->source() : spec.kitti))
                 .fileName())
        .arg(spec.index_a)
        .arg(spec.index_b);
  return QFileInfo(QString::fromStdString(spec.a)).fileName() + " + " +
         QFileInfo(QString::fromStdString(spec.b)).fileName();
}

}  // namespace

PairLoader::PairLoader(QObject* parent) : QObject(parent) {
  qRegisterMetaType<dor::ui::LoadedPair>("dor::ui::LoadedPair");
}

PairLoader::~PairLoader() = default;

void PairLoader::open(const dor::InputSpec& spec, const QString& labelsA, const QString& labelsB) {
  pendingSpec_ = spec;
  pendingLabelsA_ = labelsA;
  pendingLabelsB_ = labelsB;
  pendingBag_.reset();
  pendingDemo_ = false;
  start(false);
}

void PairLoader::openSequence(const QString& dir, std::size_t indexA, int gap) {
  pendingSpec_ = {};
  pendingSpec_.kitti = dir.toStdString();
  pendingSpec_.index_a = indexA;
  pendingSpec_.index_b = indexA + static_cast<std::size_t>(gap > 0 ? gap : gap_);
  pendingLabelsA_.clear();
  pendingLabelsB_.clear();
  pendingBag_.reset();
  pendingDemo_ = false;
  start(false, true);
}

void PairLoader::openBag(const BagChoice& bag, std::size_t indexA, int gap) {
  pendingSpec_ = {};
  pendingSpec_.index_a = indexA;
  pendingSpec_.index_b = indexA + static_cast<std::size_t>(gap > 0 ? gap : gap_);
  pendingLabelsA_.clear();
  pendingLabelsB_.clear();
  pendingBag_ = bag;
  pendingDemo_ = false;
  start(false, true);
}

void PairLoader::openDemo() {
  pendingSpec_ = {};
  pendingLabelsA_.clear();
  pendingLabelsB_.clear();
  pendingBag_.reset();
  pendingDemo_ = true;
  start(false);
}

void PairLoader::setAlign(dor::InputSpec::Align align) {
  if (demo_) return;
  pendingSpec_ = spec_;
  pendingSpec_.align = align;
  pendingLabelsA_ = labelsA_;
  pendingLabelsB_ = labelsB_;
  pendingBag_ = bag_;
  pendingDemo_ = false;
  start(true);
}

int PairLoader::maxGap() const {
  return sequence_ && sequence_->size() > 1 ? static_cast<int>(sequence_->size() - 1) : 0;
}

bool PairLoader::next() {
  if (!sequence_) return false;
  const std::size_t from = busy_ ? pendingSpec_.index_a : index_;
  const int gap = busy_ ? static_cast<int>(pendingSpec_.index_b - pendingSpec_.index_a) : gap_;
  if (from + 1 + static_cast<std::size_t>(gap) >= sequence_->size()) return false;
  stepTo(from + 1, gap);
  return true;
}

bool PairLoader::previous() {
  if (!sequence_) return false;
  const std::size_t from = busy_ ? pendingSpec_.index_a : index_;
  const int gap = busy_ ? static_cast<int>(pendingSpec_.index_b - pendingSpec_.index_a) : gap_;
  if (from == 0) return false;
  stepTo(from - 1, gap);
  return true;
}

bool PairLoader::setGap(int gap) {
  if (gap < 1) return false;
  if (!sequence_) {
    gap_ = gap;  // for the next sequence opened
    return false;
  }
  if (gap > maxGap()) return false;
  if (gap == gap_ && !busy_) return true;
  const std::size_t last = sequence_->size() - 1 - static_cast<std::size_t>(gap);
  stepTo(std::min(index_, last), gap);
  return true;
}

void PairLoader::stepTo(std::size_t index, int gap) {
  // Every option of the input carries over but those that describe the first pair alone.
  pendingSpec_ = spec_;
  pendingSpec_.index_a = index;
  pendingSpec_.index_b = index + static_cast<std::size_t>(gap);
  pendingSpec_.pose_b_to_a.clear();
  pendingSpec_.time_a.reset();
  pendingSpec_.time_b.reset();
  pendingLabelsA_.clear();
  pendingLabelsB_.clear();
  pendingBag_ = bag_;
  pendingDemo_ = false;
  start(true);
}

void PairLoader::start(bool stepped, bool fitGap) {
  const std::uint64_t serial = ++serial_;
  if (!busy_) {
    busy_ = true;
    emit busyChanged(true);
  }
  const dor::InputSpec spec = pendingSpec_;
  const std::string labelsA = pendingLabelsA_.toStdString(), labelsB = pendingLabelsB_.toStdString();
  const bool demo = pendingDemo_;
  const std::optional<BagChoice> bag = pendingBag_;
  const dor::AlignParams alignParams = alignParams_;
  auto* watcher = new QFutureWatcher<Outcome>(this);
  connect(watcher, &QFutureWatcher<Outcome>::finished, this, [this, watcher, serial, demo, bag] {
    watcher->deleteLater();
    if (serial != serial_) return;  // a newer request replaced this one
    busy_ = false;
    Outcome outcome = watcher->result();
    if (outcome.error.isEmpty()) {
      const dor::InputSpec& spec = outcome.spec;
      spec_ = spec;
      demo_ = demo;
      labelsA_ = pendingLabelsA_;
      labelsB_ = pendingLabelsB_;
      sequence_ = std::move(outcome.sequence);
      bag_ = bag;
      index_ = sequence_ ? spec.index_a : 0;
      if (sequence_ && spec.index_b > spec.index_a) gap_ = static_cast<int>(spec.index_b - spec.index_a);
    }
    emit busyChanged(false);
    if (outcome.error.isEmpty())
      emit loaded(outcome.loaded);
    else
      emit failed(outcome.error);
  });
  watcher->setFuture(QtConcurrent::run([spec, labelsA, labelsB, demo, bag, stepped, fitGap, alignParams] {
    Outcome outcome;
    outcome.spec = spec;
    try {
      std::shared_ptr<dor::FramePair> pair;
      if (demo) {
        pair = std::make_shared<dor::FramePair>(makeDemoPair());
        outcome.loaded.description = "the demo scene";
        outcome.loaded.key = "demo";
      } else {
        auto& s = outcome.spec;
        if (bag && !s.sequence) s.sequence = dor::ui::openBag(*bag);  // kept for the steps that follow
        outcome.sequence = s.kitti.empty() ? s.sequence : dor::openKittiScans(s.kitti);
        if (outcome.sequence) {
          const std::size_t n = outcome.sequence->size();
          if (fitGap && n >= 2) {
            // A remembered gap larger than this sequence allows shrinks to what it allows.
            s.index_b = std::min(s.index_b, n - 1);
            s.index_a = std::min(s.index_a, s.index_b - 1);
          }
          if (s.index_a >= n || s.index_b >= n)
            throw std::runtime_error(outcome.sequence->source() + ": pair " + std::to_string(s.index_a) +
                                     " " + std::to_string(s.index_b) + " is beyond the " + std::to_string(n) +
                                     " scans");
        }
        dor::InputSpec load = s;
        load.sequence = outcome.sequence;  // a KITTI folder is read once
        pair = std::make_shared<dor::FramePair>(dor::loadFramePair(load, alignParams));
        outcome.loaded.description = describe(s, outcome.sequence.get());
        outcome.loaded.key = QString::fromStdString(pair->a.source + "\n" + pair->b.source);
      }
      // Ground truth: the files given (a bad one is an error), else the labels/ beside the scans
      // (a bad one is a warning: nobody asked for it).
      auto truth = std::make_shared<GroundTruth>();
      for (const int frame : {0, 1}) {
        auto& labels = frame == 0 ? truth->a : truth->b;
        auto& source = frame == 0 ? truth->source_a : truth->source_b;
        const dor::Frame& f = frame == 0 ? pair->a : pair->b;
        const std::string& given = frame == 0 ? labelsA : labelsB;
        if (!given.empty()) {
          labels = readFrameTruth(given, f);
          source = given;
          continue;
        }
        const auto beside = labelFileBeside(f.source);
        if (!beside) continue;
        try {
          labels = readFrameTruth(*beside, f);
          source = *beside;
        } catch (const std::exception& e) {
          pair->warnings.push_back(std::string("ground truth not shown: ") + e.what());
        }
      }
      outcome.loaded.pair = pair;
      outcome.loaded.truth = truth;
      outcome.loaded.stepped = stepped;
    } catch (const std::exception& e) {
      outcome.error = QString::fromStdString(e.what());
    }
    return outcome;
  }));
}

}  // namespace dor::ui
