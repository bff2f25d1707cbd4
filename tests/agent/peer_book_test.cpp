#include "agent/peer_book.h"

#include <gtest/gtest.h>

namespace swarm::agent {
namespace {

PeerEstimate Estimate(int id, int64_t step, std::vector<int> saw = {}) {
  PeerEstimate e;
  e.robot_id = id;
  e.step = step;
  e.pose = Pose2(static_cast<double>(id), 0.0, 0.0);
  e.covariance = Eigen::Matrix3d::Identity() * 0.01;
  e.detected_ids = std::move(saw);
  return e;
}

TEST(PeerBook, CompleteWaitsForEveryEstimateAndAnnouncedDetection) {
  PeerBook book(1, {1, 2, 3});
  EXPECT_FALSE(book.Complete(5));
  book.AddEstimate(Estimate(2, 5));
  book.AddEstimate(Estimate(3, 5, {1}));  // robot 3 saw us: its detection must come too
  std::vector<int> missing;
  EXPECT_FALSE(book.Complete(5, &missing));
  EXPECT_EQ(missing, std::vector<int>{3});
  DetectionOfUs detection;
  detection.detector_id = 3;
  detection.step = 5;
  detection.range_bearing = Eigen::Vector2d(2.0, 0.1);
  book.AddDetection(detection);
  EXPECT_TRUE(book.Complete(5));
}

TEST(PeerBook, GonePeersAreNotWaitedForUntilTheyReport) {
  PeerBook book(1, {1, 2});
  book.MarkGone(2);
  EXPECT_TRUE(book.Complete(9));
  book.AddEstimate(Estimate(2, 10));
  EXPECT_TRUE(book.alive(2));
  EXPECT_FALSE(book.Complete(11));
}

DetectionOfUs DetectionBy(int detector, int64_t step) {
  DetectionOfUs detection;
  detection.detector_id = detector;
  detection.step = step;
  detection.range_bearing = Eigen::Vector2d(1.5, 0.2);
  return detection;
}

const Eigen::Matrix2d kSensorCovariance = Eigen::Matrix2d::Identity() * 1e-4;

TEST(PeerBook, ReleasedEstimatesJoinOurSightingsOfTheSameStep) {
  PeerBook book(1, {1, 2, 3});
  book.AddOwnSightings(4, {{2, Eigen::Vector2d(1.0, 0.0)}, {3, Eigen::Vector2d(2.0, 0.0)}});
  book.AddEstimate(Estimate(2, 4));
  const auto groups = book.TakeReleased(1.0, 4, kSensorCovariance);
  ASSERT_EQ(groups.size(), 1u);
  ASSERT_EQ(groups[0].items.size(), 1u);  // no estimate of robot 3 at step 4: nothing for it
  EXPECT_EQ(groups[0].step, 4);
  EXPECT_EQ(groups[0].items[0].peer_id, 2);
  EXPECT_FALSE(groups[0].items[0].we_are_target);
  EXPECT_TRUE(groups[0].items[0].sighting.other_pose.isApprox(Pose2(2.0, 0.0, 0.0)));
  EXPECT_TRUE(book.TakeReleased(2.0, 4, kSensorCovariance).empty());  // handed out once
}

TEST(PeerBook, MessagesWaitForTheirReleaseTimeAndComeOldestFirst) {
  PeerBook book(1, {1, 2, 3});
  book.AddDetection(DetectionBy(2, 7), 0.5);
  book.AddDetection(DetectionBy(3, 5), 0.3);
  EXPECT_TRUE(book.TakeReleased(0.2, 10, kSensorCovariance).empty());
  auto groups = book.TakeReleased(0.4, 10, kSensorCovariance);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].step, 5);
  EXPECT_TRUE(groups[0].items[0].we_are_target);
  book.AddDetection(DetectionBy(3, 6), 0.45);
  groups = book.TakeReleased(0.6, 10, kSensorCovariance);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].step, 6);
  EXPECT_EQ(groups[1].step, 7);
}

TEST(PeerBook, NothingNewerThanTheStepAskedForIsHandedOut) {
  PeerBook book(1, {1, 2});
  book.AddDetection(DetectionBy(2, 9), 0.0);
  EXPECT_TRUE(book.TakeReleased(5.0, 8, kSensorCovariance).empty());
  EXPECT_EQ(book.TakeReleased(5.0, 9, kSensorCovariance).size(), 1u);
}

TEST(PeerBook, ADroppedMessageCountsForLockstepButIsNeverFused) {
  PeerBook book(1, {1, 2});
  book.AddEstimate(Estimate(2, 3, {1}), -1.0);
  book.AddDetection(DetectionBy(2, 3), -1.0);
  EXPECT_TRUE(book.Complete(3));
  EXPECT_TRUE(book.TakeReleased(100.0, 3, kSensorCovariance).empty());
}

}  // namespace
}  // namespace swarm::agent
