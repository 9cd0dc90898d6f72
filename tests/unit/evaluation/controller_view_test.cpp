// The controller's view of the estimates a simulator received: newest estimate per sample,
// stale estimates never used, and AnsweredBySeq's first-answer rule.
#include "legwheel/evaluation/controller_view.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace legwheel {
namespace {

// `n` truth samples at 1 kHz, seq k stamped k ms.
std::vector<GroundTruth> Truth(int n) {
  std::vector<GroundTruth> truth(n);
  for (int k = 0; k < n; ++k) {
    truth[k].seq = k;
    truth[k].stamp_s = k * 1e-3;
  }
  return truth;
}

// An estimate answering sample `seq`, with `residual` as a tag to tell estimates apart.
ContactEstimate Answer(uint64_t seq, double residual, uint32_t status = kEstimateOk) {
  ContactEstimate e;
  e.seq = seq;
  e.stamp_s = seq * 1e-3;
  e.status = status;
  e.residual = residual;
  return e;
}

TEST(ControllerView, EachSampleGetsTheNewestEstimateReceivedByThen) {
  const auto truth = Truth(10);
  // Estimate of seq 2 arrives while seq 4 is published, seq 3's at seq 5.
  const std::vector<ContactEstimate> received = {Answer(2, 2.0), Answer(3, 3.0)};
  const std::vector<EstimateArrival> arrivals = {{2, 4}, {3, 5}};
  const auto view = ControllerView(truth, received, arrivals);
  ASSERT_EQ(view.size(), 6u);  // samples 4..9 covered
  EXPECT_EQ(view[0].seq, 4u);
  EXPECT_DOUBLE_EQ(view[0].residual, 2.0);
  EXPECT_DOUBLE_EQ(view[0].stamp_s, 4e-3);
  EXPECT_DOUBLE_EQ(view[1].residual, 3.0);
  EXPECT_DOUBLE_EQ(view[5].residual, 3.0);
}

TEST(ControllerView, AnOlderEstimateArrivingLateDoesNotReplaceANewerOne) {
  const auto truth = Truth(6);
  const std::vector<ContactEstimate> received = {Answer(3, 3.0), Answer(1, 1.0)};
  const std::vector<EstimateArrival> arrivals = {{3, 3}, {1, 4}};
  const auto view = ControllerView(truth, received, arrivals);
  ASSERT_EQ(view.size(), 3u);
  for (const auto& e : view) EXPECT_DOUBLE_EQ(e.residual, 3.0);
}

TEST(ControllerView, EstimatesMarkedStaleAreNeverUsed) {
  const auto truth = Truth(6);
  const std::vector<ContactEstimate> received = {Answer(1, 1.0), Answer(2, 2.0, kEstimateStale)};
  const std::vector<EstimateArrival> arrivals = {{1, 1}, {2, 3}};
  ControllerViewGaps gaps;
  const auto view = ControllerView(truth, received, arrivals, 0.0, &gaps);
  ASSERT_EQ(view.size(), 5u);
  for (const auto& e : view) EXPECT_DOUBLE_EQ(e.residual, 1.0);
  EXPECT_EQ(gaps.estimates_stale_skipped, 1u);
}

TEST(ControllerView, SampleWithOnlyAnEstimateOlderThanTheLimitIsUncovered) {
  const auto truth = Truth(40);
  // One estimate, of seq 0, received at once; nothing after it (an outage).
  const std::vector<ContactEstimate> received = {Answer(0, 0.0)};
  ControllerViewGaps gaps;
  const auto view = ControllerView(truth, received, {}, 0.02, &gaps);
  ASSERT_EQ(view.size(), 21u);  // samples 0..20 are at most 20 ms after it
  EXPECT_EQ(view.back().seq, 20u);
  EXPECT_EQ(gaps.samples_too_old, 19u);
  // Without a limit, every sample keeps the old estimate.
  EXPECT_EQ(ControllerView(truth, received, {}).size(), 40u);
}

TEST(ControllerView, NegativeAgeLimitIsRefused) {
  EXPECT_THROW(ControllerView(Truth(2), {}, {}, -1.0), std::invalid_argument);
}

TEST(AnsweredBySeq, KeepsTheFirstAnswerOfEachSeqSortedBySeq) {
  const std::vector<ContactEstimate> received = {Answer(5, 1.0), Answer(3, 2.0), Answer(5, 3.0)};
  const auto answered = AnsweredBySeq(received);
  ASSERT_EQ(answered.size(), 2u);
  EXPECT_EQ(answered[0].seq, 3u);
  EXPECT_EQ(answered[1].seq, 5u);
  EXPECT_DOUBLE_EQ(answered[1].residual, 1.0);
}

}  // namespace
}  // namespace legwheel
