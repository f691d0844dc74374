#include <gtest/gtest.h>

#include "dor/core/Evaluation.hpp"

TEST(Evaluation, ScoresKnownCounts) {
  // 8 static points (class 40), 4 moving points of one instance (class 252, instance 1).
  std::vector<std::uint32_t> truth(8, 40);
  truth.insert(truth.end(), 4, 252u | (1u << 16));
  std::vector<std::uint8_t> labels(12, 0);
  labels[0] = 3;                           // one static point removed
  labels[8] = labels[9] = labels[10] = 3;  // three of four moving points found
  const auto e = dor::evaluate(labels, truth);
  EXPECT_DOUBLE_EQ(e.sa, 100.0 * 7 / 8);
  EXPECT_DOUBLE_EQ(e.da, 75.0);
  EXPECT_DOUBLE_EQ(e.aa, std::sqrt(87.5 * 75.0));
  EXPECT_DOUBLE_EQ(e.iou, 100.0 * 3 / 5);
  EXPECT_EQ(e.objects, 0);  // fewer than 15 points
}

TEST(Evaluation, ObjectAccuracyNeedsHalfOnTheRightSide) {
  std::vector<std::uint32_t> truth;
  truth.insert(truth.end(), 20, 255u | (1u << 16));  // moving, 20 points
  truth.insert(truth.end(), 20, 10u | (2u << 16));   // parked car, 20 points
  std::vector<std::uint8_t> labels(40, 0);
  for (int i = 0; i < 10; ++i) labels[static_cast<std::size_t>(i)] = 3;   // half the mover: correct
  for (int i = 20; i < 31; ++i) labels[static_cast<std::size_t>(i)] = 3;  // 11 of 20 car points: wrong
  const auto e = dor::evaluate(labels, truth);
  EXPECT_EQ(e.objects, 2);
  EXPECT_EQ(e.objects_correct, 1);
  EXPECT_DOUBLE_EQ(e.object_accuracy, 50.0);
}

TEST(Evaluation, ObjectsBeyondThirtyMetresAreNotCounted) {
  std::vector<std::uint32_t> truth(20, 255u | (1u << 16));
  std::vector<std::uint8_t> labels(20, 3);
  dor::Cloud points;
  for (int i = 0; i < 20; ++i) points.push_back(dor::Point{40.f, 0.f, 0.f, 0.f});
  EXPECT_EQ(dor::evaluate(labels, truth, &points).objects, 0);
  EXPECT_EQ(dor::evaluate(labels, truth).objects, 1);
}

TEST(Evaluation, SlowMoversAreScoredApart) {
  std::vector<std::uint32_t> truth(10, 40);
  truth.insert(truth.end(), 20, 252u | (1u << 16));  // a fast car, 20 points
  truth.insert(truth.end(), 20, 252u | (2u << 16));  // a slow one
  std::vector<std::uint8_t> labels(50, 0);
  for (int i = 10; i < 30; ++i) labels[static_cast<std::size_t>(i)] = 3;  // the fast car removed
  for (int i = 30; i < 35; ++i) labels[static_cast<std::size_t>(i)] = 3;  // a quarter of the slow one
  dor::EvaluationOptions options;
  options.slow_instances = {2};
  const auto e = dor::evaluate(labels, truth, nullptr, options);
  EXPECT_EQ(e.gt_dynamic, 20u);
  EXPECT_DOUBLE_EQ(e.da, 100.0);
  EXPECT_DOUBLE_EQ(e.iou, 100.0);
  EXPECT_EQ(e.gt_slow, 20u);
  EXPECT_DOUBLE_EQ(e.slow_da, 25.0);
  EXPECT_EQ(e.objects, 1);  // the slow one is not counted
  ASSERT_EQ(e.instances.size(), 2u);
  EXPECT_FALSE(e.instances[0].slow);
  EXPECT_EQ(e.instances[0].removed, 20);
  EXPECT_TRUE(e.instances[1].slow);
  EXPECT_EQ(e.instances[1].points, 20);
  EXPECT_EQ(e.instances[1].removed, 5);
  const auto all = dor::evaluate(labels, truth);  // without the option: one mover among others
  EXPECT_DOUBLE_EQ(all.da, 62.5);
  EXPECT_EQ(all.objects, 2);
}

TEST(Evaluation, SizeMismatchThrows) {
  EXPECT_THROW(dor::evaluate({0, 0}, {0}), std::invalid_argument);
}
