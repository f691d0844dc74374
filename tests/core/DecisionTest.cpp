// decideCluster on hand-made evidence: every rule that keeps or removes a cluster, and that it
// says so in the reason.
#include <gtest/gtest.h>

#include "dor/core/Decision.hpp"

using namespace dor;

namespace {

bool says(const ClusterDecision& d, const std::string& text) {
  return d.reason.find(text) != std::string::npos;
}

// A 200-point cluster, fully observed, not tracked.
ClusterEvidence untracked(int vacated) {
  ClusterEvidence e;
  e.points = 200;
  e.observed = 180;
  e.vacated = vacated;
  e.occluded = 20;
  e.untracked = "no partner in the other frame";
  return e;
}

// A car 29 m ahead driving away along its own axis at 8.5 m/s: 97 % aligned both ways, few of
// its points vacated (its sides slide along themselves), the places its rear face left seen empty.
ClusterEvidence leadingCar() {
  ClusterEvidence e;
  e.points = 300;
  e.observed = 280;
  e.vacated = 11;  // 4 %
  e.tracked = true;
  e.shift = {0.85f, 0.f};
  e.registered_shift = 0.85;
  e.aligned_share = 0.97;
  e.mutual = true;
  e.reverse_error = 0.03;
  e.swept_observed = 40;
  e.swept_vacated = 36;
  e.arrival_observed = 30;
  e.arrival_vacated = 27;
  e.min_shift = 0.12;
  return e;
}

}  // namespace

TEST(Decision, TooSmallClustersAreKeptAndSaySo) {
  ClusterEvidence e = untracked(5);
  e.points = 4;
  const auto d = decideCluster(e, {});
  EXPECT_FALSE(d.dynamic);
  EXPECT_EQ(d.rule, "too small to judge");
  EXPECT_TRUE(says(d, "too small to judge"));
}

TEST(Decision, AnUntrackedClusterGoesByItsVacatedShare) {
  const auto gone = decideCluster(untracked(150), {});
  EXPECT_TRUE(gone.dynamic);
  EXPECT_TRUE(says(gone, "removed"));
  EXPECT_TRUE(says(gone, "vacated 83%"));
  EXPECT_TRUE(says(gone, "not tracked: no partner"));
  const auto stays = decideCluster(untracked(10), {});
  EXPECT_FALSE(stays.dynamic);
  EXPECT_TRUE(says(stays, "kept"));
}

TEST(Decision, PaperModeRemovesFromTheThresholdUp) {
  DecisionParams paper;
  paper.motion.enabled = false;
  ClusterEvidence e = untracked(90);  // exactly half of the observed points
  e.tracked = true;                   // tracking is not consulted with the motion cue off
  e.shift = {5, 0};
  EXPECT_TRUE(decideCluster(e, paper).dynamic);
  e.vacated = 89;
  EXPECT_FALSE(decideCluster(e, paper).dynamic);
  EXPECT_EQ(decideCluster(e, paper).cues.size(), 1u);
}

TEST(Decision, LittleObservedCountsLittle) {
  ClusterEvidence e = untracked(10);
  e.observed = 12;  // 6 % observed, all but two vacated
  e.occluded = 188;
  const auto d = decideCluster(e, {});
  EXPECT_FALSE(d.dynamic);
  EXPECT_TRUE(says(d, "of the 6% observed"));
}

TEST(Decision, ALeadingCarTrackedAlongItsAxisIsRemovedAndEveryCueIsNamed) {
  const auto d = decideCluster(leadingCar(), {});
  EXPECT_TRUE(d.dynamic) << d.reason;
  EXPECT_FALSE(d.ambiguous) << d.reason;
  EXPECT_TRUE(says(d, "tracked 8.5 m/s")) << d.reason;
  EXPECT_TRUE(says(d, "97% aligned"));
  EXPECT_TRUE(says(d, "reverse registration agrees"));
  EXPECT_TRUE(says(d, "vacated 4%"));
  EXPECT_TRUE(says(d, "few vacated is no evidence against a tracked motion"));
  EXPECT_TRUE(says(d, "36 of 40 seen empty"));
  ASSERT_EQ(d.cues.size(), 3u);
  EXPECT_NEAR(d.speed, 8.5, 1e-6);
}

TEST(Decision, NoSingleThresholdFlipsAWellTrackedObject) {
  // 84.8 % aligned against a limit of 85 %: one slider step must not flip a whole car.
  ClusterEvidence e = leadingCar();
  e.aligned_share = 0.848;
  EXPECT_TRUE(decideCluster(e, {}).dynamic);
  DecisionParams p;
  for (double limit : {0.8 * 0.85, 0.85, 1.0}) {
    p.motion.min_aligned_share = limit;
    EXPECT_TRUE(decideCluster(e, p).dynamic) << limit;
  }
}

TEST(Decision, AShiftWhosePlacesAreStillSeenIsNotTrusted) {
  // A wall seen over different lengths registers 60 cm along itself; the places it "left" are
  // still matched in the other frame.
  ClusterEvidence e = leadingCar();
  e.vacated = 0;
  e.swept_vacated = 0;
  e.arrival_vacated = 1;
  const auto d = decideCluster(e, {});
  EXPECT_FALSE(d.dynamic) << d.reason;
  EXPECT_TRUE(says(d, "0 of 40 seen empty"));
  EXPECT_TRUE(says(d, "x0.00 as the swept places confirm it")) << d.reason;
}

// A parked car 7 m away registered onto the car overtaking it (5.4 m/s over 0.5 s): where it
// went, nothing stood in A, but of the places it left none was seen empty and most are held in B
// by a standing object, the car itself. Pooled, the swept places confirm the motion; held, the
// places it left say it stayed.
TEST(Decision, AParkedCarPairedWithTheCarPassingItIsKeptByThePlacesItLeft) {
  ClusterEvidence e;
  e.points = 1020;
  e.observed = 502;
  e.vacated = 0;
  e.tracked = true;
  e.gap = 0.5;
  e.shift = {2.71f, 0.f};
  e.registered_shift = 2.71;
  e.aligned_share = 0.65;
  e.mutual = true;
  e.reverse_error = 0.03;
  e.reverse_aligned_share = 0.86;
  e.swept_observed = 502;
  e.swept_vacated = 0;
  e.arrival_observed = 861;
  e.arrival_vacated = 858;
  e.min_shift = 0.4;
  EXPECT_TRUE(decideCluster(e, {}).dynamic);
  e.swept_held = 463;
  const auto d = decideCluster(e, {});
  EXPECT_FALSE(d.dynamic) << d.reason;
  EXPECT_TRUE(says(d, "463 of the places it left held by a standing object, 0 seen empty")) << d.reason;
}

TEST(Decision, AShiftWithNothingSeenOfItsPlacesNeedsMoreThanTheRegistration) {
  ClusterEvidence e = leadingCar();
  e.swept_observed = e.swept_vacated = e.arrival_observed = e.arrival_vacated = 0;
  e.vacated = 0;
  EXPECT_FALSE(decideCluster(e, {}).dynamic);
}

TEST(Decision, ASlowMoverBelowTheMatchToleranceGoesByItsRegistration) {
  // A pedestrian at 1.4 m/s: 14 cm in 0.1 s, within the match tolerance, so nothing is vacated.
  ClusterEvidence e = leadingCar();
  e.shift = {0.14f, 0.f};
  e.registered_shift = 0.14;
  e.vacated = 0;
  e.swept_observed = e.swept_vacated = e.arrival_observed = e.arrival_vacated = 0;
  e.min_shift = 0.05;
  const auto d = decideCluster(e, {});
  EXPECT_TRUE(d.dynamic) << d.reason;
  EXPECT_NEAR(d.speed, 1.4, 1e-6);
  // Still: within the noise, it stays.
  e.shift = {0.02f, 0.f};
  e.registered_shift = 0.02;
  EXPECT_FALSE(decideCluster(e, {}).dynamic);
}

TEST(Decision, AFacesMotionAlongItselfCountsAsItsSweptPlacesConfirmIt) {
  ClusterEvidence e = leadingCar();
  e.face_normal = {0, 1};  // a wall along x: the shift is all along it
  e.swept_observed = e.arrival_observed = 0;
  e.swept_vacated = e.arrival_vacated = 0;
  e.vacated = 0;
  const auto unconfirmed = decideCluster(e, {});
  EXPECT_FALSE(unconfirmed.dynamic) << unconfirmed.reason;
  EXPECT_TRUE(says(unconfirmed, "a face"));
  e.swept_observed = 40;
  e.swept_vacated = 38;
  EXPECT_TRUE(decideCluster(e, {}).dynamic);
}

// A slice one scan line tall of a car crossing 20 m ahead of a 16-beam sensor: its smallest
// measurable shift is the line spacing (0.7 m) across it, but along it the column spacing.
TEST(Decision, ASlicesMotionAlongItselfIsMeasuredAgainstTheSamplingAlongIt) {
  ClusterEvidence e = leadingCar();
  e.face_normal = {0, 1};
  e.shift = {0.89f, 0.f};
  e.registered_shift = 0.89;
  e.vacated = 34;        // 12 %
  e.swept_observed = 9;  // 16 of the 17 places it left or came to seen empty
  e.swept_vacated = e.arrival_observed = e.arrival_vacated = 8;
  e.min_shift = 0.71;
  const auto acrossFloor = decideCluster(e, {});
  EXPECT_FALSE(acrossFloor.dynamic) << acrossFloor.reason;
  e.min_shift_along = 0.08;
  const auto alongFloor = decideCluster(e, {});
  EXPECT_TRUE(alongFloor.dynamic) << alongFloor.reason;
  EXPECT_TRUE(says(alongFloor, "counted x0.63 against 8 cm")) << alongFloor.reason;
}

TEST(Decision, AnErringTransformWeakensTheEvidenceTakenThroughIt) {
  ClusterEvidence e = untracked(150);
  e.transform_error = 0.25;
  const auto d = decideCluster(e, {});
  EXPECT_TRUE(says(d, "for the transform's error of 25 cm"));
  EXPECT_LT(d.cues.front().weight, 0.2);
}

TEST(Decision, DisagreeingCuesAreMarkedAmbiguousWithTheSideTaken) {
  // Most points vacated, but registered in place, well aligned.
  ClusterEvidence e = untracked(170);
  e.tracked = true;
  e.aligned_share = 0.95;
  e.mutual = true;
  e.min_shift = 0.1;
  const auto d = decideCluster(e, {});
  EXPECT_TRUE(d.ambiguous);
  EXPECT_TRUE(says(d, "ambiguous"));
  EXPECT_TRUE(says(d, d.dynamic ? "removed" : "kept"));
}
