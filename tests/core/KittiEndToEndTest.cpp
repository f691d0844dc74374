#include <gtest/gtest.h>

#include <filesystem>

#include "dor/core/Evaluation.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/PointCloudIO.hpp"

namespace {
const std::string kSequence = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";
}

// The real KITTI pair 0 -> 1 with ground-truth poses and default parameters.
TEST(KittiEndToEnd, Pair01MeetsTheAccuracyFloor) {
  if (!std::filesystem::exists(kSequence))
    GTEST_SKIP() << "no KITTI data at " << kSequence << " (only in the project's workspace)";
  dor::InputSpec spec;
  spec.kitti = kSequence;
  const auto pair = dor::loadFramePair(spec);
  EXPECT_TRUE(pair.warnings.empty());
  const auto result = dor::runPipeline(pair, dor::PipelineParams{});
  const auto truth = dor::readSemanticKittiLabels(*dor::openKittiSequence(kSequence).labelPath(0));
  const auto e = dor::evaluate(result.a.labels, truth, pair.a.cloud.get());
  std::cout << "SA " << e.sa << " DA " << e.da << " IoU " << e.iou << " objects " << e.object_accuracy
            << "\n";
  EXPECT_GE(e.sa, 99.0);
  EXPECT_GE(e.da, 80.0);
}
