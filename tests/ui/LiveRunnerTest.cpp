#include <gtest/gtest.h>

#include <QSignalSpy>

#include "TestPairs.hpp"
#include "TestUtil.hpp"
#include "dor/ui/LiveRunner.hpp"

using namespace dor::ui;

namespace {

struct Collected {
  std::vector<RunOutput> outputs;
  QStringList errors;
};

void collect(LiveRunner& runner, Collected& c) {
  QObject::connect(&runner, &LiveRunner::finished, [&c](const RunOutput& o) { c.outputs.push_back(o); });
  QObject::connect(&runner, &LiveRunner::failed, [&c](const QString& e) { c.errors << e; });
}

}  // namespace

TEST(LiveRunner, RecomputesOnlyTheStagesDownstreamOfAChange) {
  const auto pair = test::smallStreetPair();
  if (!pair) GTEST_SKIP() << "built without dor_sim";
  LiveRunner runner;
  runner.setDebounceMs(0);
  Collected c;
  collect(runner, c);
  dor::PipelineParams p;
  runner.setPair(pair, p);
  ASSERT_TRUE(test::waitUntil([&] { return c.outputs.size() == 1; }, 120000));
  EXPECT_EQ(c.outputs[0].recomputed.front(), "motion");
  EXPECT_FALSE(runner.busy());

  p.change.visibility.match_tolerance = 0.25;
  runner.request(p);
  ASSERT_TRUE(test::waitUntil([&] { return c.outputs.size() == 2; }));
  EXPECT_EQ(c.outputs[1].recomputed, (std::vector<std::string>{"change", "decision"}));

  p.decision.evidence.vacated_share = 0.3;
  runner.request(p);
  ASSERT_TRUE(test::waitUntil([&] { return c.outputs.size() == 3; }));
  EXPECT_EQ(c.outputs[2].recomputed, (std::vector<std::string>{"decision"}));
  EXPECT_DOUBLE_EQ(c.outputs[2].params.decision.evidence.vacated_share, 0.3);
  EXPECT_TRUE(c.errors.isEmpty());
}

TEST(LiveRunner, DebouncesBurstsAndDropsStaleResults) {
  const auto pair = test::smallStreetPair();
  if (!pair) GTEST_SKIP() << "built without dor_sim";
  LiveRunner runner;
  runner.setDebounceMs(80);
  Collected c;
  collect(runner, c);
  QSignalSpy busy(&runner, &LiveRunner::busyChanged);
  dor::PipelineParams p;
  runner.setPair(pair, p);
  EXPECT_TRUE(runner.busy());
  // While the first run goes, a burst of slider moves: only the last one may show.
  for (int i = 1; i <= 10; ++i) {
    p.cluster.tolerance = 0.6 + 0.01 * i;
    runner.request(p);
    QTest::qWait(5);
  }
  ASSERT_TRUE(test::waitUntil([&] { return !runner.busy(); }, 120000));
  QTest::qWait(200);
  ASSERT_EQ(c.outputs.size(), 1u);
  EXPECT_NEAR(c.outputs[0].params.cluster.tolerance, 0.7, 1e-9);
  EXPECT_GE(busy.count(), 2);
  EXPECT_FALSE(busy.last()[0].toBool());
}

TEST(LiveRunner, ReportsInvalidParametersAndKeepsWorking) {
  const auto pair = test::smallStreetPair();
  if (!pair) GTEST_SKIP() << "built without dor_sim";
  LiveRunner runner;
  runner.setDebounceMs(0);
  Collected c;
  collect(runner, c);
  dor::PipelineParams bad;
  bad.cluster.min_size = 100;
  bad.cluster.max_size = 10;
  runner.setPair(pair, bad);
  ASSERT_TRUE(test::waitUntil([&] { return !c.errors.isEmpty(); }));
  EXPECT_TRUE(c.errors[0].contains("cluster.max_size"));
  runner.runNow(dor::PipelineParams{});
  ASSERT_TRUE(test::waitUntil([&] { return c.outputs.size() == 1; }, 120000));
}
