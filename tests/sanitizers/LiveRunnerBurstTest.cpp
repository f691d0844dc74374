// Requests, new pairs and the runner's destruction while a run is in flight: each hand-off
// between the GUI thread and the runner's worker is one that ThreadSanitizer checks.
#include <gtest/gtest.h>

#include "../ui/TestPairs.hpp"
#include "../ui/TestUtil.hpp"
#include "dor/ui/LiveRunner.hpp"

using namespace dor::ui;

TEST(LiveRunnerBurst, InterleavedRequestsAndPairsEndOnTheLastRequest) {
  const auto pair = test::smallStreetPair();
  if (!pair) GTEST_SKIP() << "built without dor_sim";
  LiveRunner runner;
  runner.setDebounceMs(0);
  std::vector<RunOutput> outputs;
  QStringList stages;
  QObject::connect(&runner, &LiveRunner::finished, [&](const RunOutput& o) { outputs.push_back(o); });
  QObject::connect(&runner, &LiveRunner::stageChanged, [&](const QString& s) { stages << s; });
  dor::PipelineParams p;
  for (int i = 0; i < 40; ++i) {
    p.cluster.tolerance = 0.5 + 0.01 * i;
    if (i % 10 == 0)
      runner.setPair(pair, p);
    else
      runner.request(p);
    test::waitUntil([] { return false; }, i % 3 == 0 ? 30 : 2);
  }
  ASSERT_TRUE(test::waitUntil([&] { return !runner.busy(); }, 300000));
  ASSERT_FALSE(outputs.empty());
  EXPECT_NEAR(outputs.back().params.cluster.tolerance, 0.89, 1e-9);
  EXPECT_GT(outputs.back().result->a.labels.size(), 0u);
  EXPECT_FALSE(stages.isEmpty());
}

TEST(LiveRunnerBurst, DestroyedWhileRunning) {
  const auto pair = test::smallStreetPair();
  if (!pair) GTEST_SKIP() << "built without dor_sim";
  for (int wait : {0, 20, 200}) {
    bool started = false;
    {
      LiveRunner runner;
      runner.setDebounceMs(0);
      QObject::connect(&runner, &LiveRunner::stageChanged, [&] { started = true; });
      runner.setPair(pair, dor::PipelineParams{});
      test::waitUntil([] { return false; }, wait);
    }
    // Nothing the destroyed runner's worker queued may arrive now.
    test::waitUntil([] { return false; }, 50);
    SUCCEED() << "waited " << wait << " ms, started: " << started;
  }
}
