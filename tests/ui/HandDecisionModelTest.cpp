// The hand decisions as a model, without widgets: flips and their undo, decisions kept per
// pair, following their object through re-clustering, saved and loaded; parameter undo steps.
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTemporaryDir>
#include <QUndoStack>
#include <algorithm>

#include "TestPairs.hpp"
#include "dor/core/HandDecisions.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/ui/HandDecisionModel.hpp"
#include "dor/ui/ParamsCommand.hpp"

using namespace dor::ui;

namespace {

std::shared_ptr<const dor::PipelineResult> run(const dor::FramePair& pair,
                                               const dor::PipelineParams& params = {}) {
  return std::make_shared<dor::PipelineResult>(dor::runPipeline(pair, params));
}

// The largest kept cluster of frame A: flipping it removes many points.
const dor::Cluster& largestKept(const dor::PipelineResult& r) {
  const dor::Cluster* best = nullptr;
  for (const auto& c : r.clusters)
    if (c.frame == 0 && !c.dynamic && c.part_of < 0 && (!best || c.indices.size() > best->indices.size()))
      best = &c;
  return *best;
}

bool removed(const dor::PipelineResult& r, int id) {
  for (const auto& c : r.clusters)
    if (c.id == id) return c.dynamic;
  return false;
}

class Decisions : public testing::Test {
 protected:
  void SetUp() override {
    pair_ = test::smallStreetPair();
    if (!pair_) GTEST_SKIP() << "built without the scene generator";
    base_ = run(*pair_);
    model_.setPair("pair 1", "pair 1", pair_.get());
    model_.setBase(base_);
  }
  std::shared_ptr<const dor::FramePair> pair_;
  std::shared_ptr<const dor::PipelineResult> base_;
  HandDecisionModel model_;
  QUndoStack stack_;
};

}  // namespace

TEST_F(Decisions, AFlipChangesTheShownResultAndUndoRestoresIt) {
  const dor::Cluster& target = largestKept(*base_);
  const auto removedBefore = base_->count(base_->a, dor::PointLabel::Dynamic);
  QSignalSpy shown(&model_, &HandDecisionModel::shownChanged);
  stack_.push(model_.flipCommand(target.id));
  EXPECT_EQ(shown.count(), 1);
  EXPECT_TRUE(removed(*model_.shown(), target.id));
  EXPECT_EQ(model_.shown()->count(model_.shown()->a, dor::PointLabel::Dynamic),
            removedBefore + target.indices.size());
  EXPECT_EQ(model_.decidedClusters(), std::set<int>{target.id});
  EXPECT_TRUE(model_.unsaved());
  // The pipeline's own result is untouched.
  EXPECT_FALSE(removed(*model_.base(), target.id));

  stack_.undo();
  EXPECT_FALSE(removed(*model_.shown(), target.id));
  EXPECT_TRUE(model_.decisions().empty());
  EXPECT_FALSE(model_.unsaved());
  stack_.redo();
  EXPECT_TRUE(removed(*model_.shown(), target.id));

  // Flipped back by hand: no decision left, since it is the pipeline's.
  stack_.push(model_.flipCommand(target.id));
  EXPECT_FALSE(removed(*model_.shown(), target.id));
  EXPECT_TRUE(model_.decisions().empty());
}

TEST_F(Decisions, AreKeptPerPairAndComeBackWithIt) {
  const dor::Cluster& target = largestKept(*base_);
  stack_.push(model_.flipCommand(target.id));
  ASSERT_EQ(model_.decisions().size(), 1u);

  // Another pair: none of the first one's decisions.
  model_.setPair("pair 2", "pair 2", pair_.get());
  EXPECT_TRUE(model_.decisions().empty());
  model_.setBase(base_);
  EXPECT_FALSE(removed(*model_.shown(), target.id));
  EXPECT_EQ(model_.unsavedPairs(), QStringList{"pair 1"});

  // Back to the first: its decision applies to the new run.
  model_.setPair("pair 1", "pair 1", pair_.get());
  model_.setBase(run(*pair_));
  EXPECT_EQ(model_.decisions().size(), 1u);
  EXPECT_TRUE(removed(*model_.shown(), target.id));

  // Undoing on another pair changes the pair the step was made on.
  model_.setPair("pair 2", "pair 2", pair_.get());
  stack_.undo();
  EXPECT_TRUE(model_.decisions("pair 1").empty());
  EXPECT_TRUE(model_.unsavedPairs().isEmpty());
}

TEST_F(Decisions, FollowTheirObjectThroughReClustering) {
  const dor::Cluster& target = largestKept(*base_);
  stack_.push(model_.flipCommand(target.id));
  // Another cluster tolerance: other ids, slightly other point sets.
  dor::PipelineParams params;
  params.cluster.tolerance = 0.45;
  const auto rerun = run(*pair_, params);
  model_.setBase(rerun);
  ASSERT_EQ(model_.decidedClusters().size(), 1u);
  const int now = *model_.decidedClusters().begin();
  EXPECT_TRUE(removed(*model_.shown(), now));
  EXPECT_EQ(model_.unmatched(), 0);
  // The same object: most of its points are the ones decided on.
  const auto& c = *std::find_if(rerun->clusters.begin(), rerun->clusters.end(),
                                [&](const dor::Cluster& k) { return k.id == now; });
  std::vector<int> common;
  auto a = target.indices, b = c.indices;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  EXPECT_GT(common.size(), a.size() / 2);
}

TEST_F(Decisions, SaveAndLoadRoundTrip) {
  const dor::Cluster& target = largestKept(*base_);
  stack_.push(model_.flipCommand(target.id));
  QTemporaryDir dir;
  const std::string path = dir.filePath("overrides.json").toStdString();
  model_.save(path);
  EXPECT_FALSE(model_.unsaved());
  const auto file = dor::loadHandDecisionsFile(path);
  ASSERT_EQ(file.decisions.size(), 1u);
  EXPECT_EQ(file.decisions, model_.decisions());
  EXPECT_EQ(file.input_a, pair_->a.source);

  HandDecisionModel other;
  other.setPair("x", "x", pair_.get());
  other.setBase(base_);
  QUndoStack stack;
  stack.push(other.replaceCommand(file.decisions, "load"));
  EXPECT_TRUE(removed(*other.shown(), target.id));
  // Applied the way dor run --overrides applies them: the same labels.
  auto direct = *base_;
  dor::applyHandDecisions(direct, file.decisions);
  EXPECT_EQ(direct.a.labels, other.shown()->a.labels);
  EXPECT_EQ(direct.b.labels, other.shown()->b.labels);
}

TEST(HandDecisionFile, BadFilesNameTheProblem) {
  QTemporaryDir dir;
  const auto write = [&](const char* text) {
    const std::string path = dir.filePath("d.json").toStdString();
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
    return path;
  };
  auto message = [](const std::string& path) {
    try {
      dor::loadHandDecisionsFile(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(write("{ broken")).find("invalid JSON"), std::string::npos);
  EXPECT_NE(message(write(R"({"cluster": {"tolerance": 1}})")).find("not a hand decision file"),
            std::string::npos);
  EXPECT_NE(message(write(R"({"format": "dor-hand-decisions", "version": 1, "decisions": [{"frame": "C",
             "decision": "dynamic", "points": [1]}]})"))
                .find("decision 0"),
            std::string::npos);
  EXPECT_NE(message(write(R"({"format": "dor-hand-decisions", "version": 1, "decisions": [{"frame": "A",
             "decision": "dynamic", "points": [1, 1e59]}]})"))
                .find("decision 0: \"points\" entry must be an integer"),
            std::string::npos);
  const std::string missing = message(dir.filePath("missing.json").toStdString());
  EXPECT_NE(missing.find("missing.json"), std::string::npos);
}

TEST(ParamsCommand, UndoesAndMergesASliderDrag) {
  QUndoStack stack;
  dor::PipelineParams applied;
  auto apply = [&](const dor::PipelineParams& p) { applied = p; };
  dor::PipelineParams a, b = a, c = a;
  b.cluster.tolerance = 0.6;
  c.cluster.tolerance = 0.7;
  // The panel already shows each value when its command is pushed.
  stack.push(new ParamsCommand("tolerance", "cluster.tolerance", a, b, apply));
  stack.push(new ParamsCommand("tolerance", "cluster.tolerance", b, c, apply));
  EXPECT_EQ(stack.count(), 1);  // one drag, one step
  dor::PipelineParams d = c;
  d.outliers.k = 20;
  stack.push(new ParamsCommand("k", "outliers.k", c, d, apply));
  EXPECT_EQ(stack.count(), 2);
  stack.undo();
  EXPECT_EQ(applied.outliers.k, 16);
  EXPECT_DOUBLE_EQ(applied.cluster.tolerance, 0.7);
  stack.undo();
  EXPECT_DOUBLE_EQ(applied.cluster.tolerance, 0.5);
  stack.redo();
  EXPECT_DOUBLE_EQ(applied.cluster.tolerance, 0.7);
}
