#include "common/dds/match_wait.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "common/dds/topics.h"
#include "common/dds/waitset.h"

namespace swarm::dds {
namespace {

using Clock = std::chrono::steady_clock;

// Each test in its own partition on the built-in loopback configuration.
std::string Partition(const char* test) {
  return std::string("match-wait-test-") + test + "-" + std::to_string(getpid());
}

bool Never() { return false; }

TEST(MatchWaitTest, OwnReaderAndWriterMatchEachOther) {
  Participant participant(kDomainId, "", Partition("own"));
  Topic<swarm_msg_PoseEstimate> topic(participant);
  Writer<swarm_msg_PoseEstimate> writer(participant, topic);
  Reader<swarm_msg_PoseEstimate> reader(participant, topic);
  MatchWait wait(participant);
  wait.Require(writer, 1);
  wait.Require(reader, 1);
  EXPECT_TRUE(wait.Wait(Clock::now() + std::chrono::seconds(10), Never));
  EXPECT_TRUE(wait.Satisfied());
}

TEST(MatchWaitTest, WakesWhenALateReaderMatches) {
  Participant participant(kDomainId, "", Partition("late"));
  Topic<swarm_msg_PoseEstimate> topic(participant);
  Writer<swarm_msg_PoseEstimate> writer(participant, topic);
  MatchWait wait(participant);
  wait.Require(writer, 1);
  EXPECT_FALSE(wait.Satisfied());
  // One domain per process: the late reader joins the same participant, which matches its
  // own writer like any other reader.
  std::unique_ptr<Reader<swarm_msg_PoseEstimate>> reader;
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    reader = std::make_unique<Reader<swarm_msg_PoseEstimate>>(participant, topic);
  });
  EXPECT_TRUE(wait.Wait(Clock::now() + std::chrono::seconds(10), Never));
  late.join();
  EXPECT_EQ(writer.MatchedReaders(), 1);
}

TEST(MatchWaitTest, GivesUpAtTheDeadlineOrOnStop) {
  Participant participant(kDomainId, "", Partition("deadline"));
  Topic<swarm_msg_PoseEstimate> topic(participant);
  Writer<swarm_msg_PoseEstimate> writer(participant, topic);
  MatchWait wait(participant);
  wait.Require(writer, 1);  // nobody reads this partition
  EXPECT_FALSE(wait.Wait(Clock::now() + std::chrono::milliseconds(300), Never));
  EXPECT_FALSE(wait.Wait(Clock::now() + std::chrono::seconds(60), [] { return true; }));
}

TEST(MatchWaitTest, RestoresTheStatusMasksAndLeavesReadConditionsWorking) {
  Participant participant(kDomainId, "", Partition("restore"));
  Topic<swarm_msg_ProcessStatus> topic(participant);
  Writer<swarm_msg_ProcessStatus> writer(participant, topic);
  Reader<swarm_msg_ProcessStatus> reader(participant, topic);
  uint32_t reader_mask = 0, writer_mask = 0;
  ASSERT_EQ(dds_get_status_mask(reader.handle(), &reader_mask), DDS_RETCODE_OK);
  ASSERT_EQ(dds_get_status_mask(writer.handle(), &writer_mask), DDS_RETCODE_OK);
  {
    MatchWait wait(participant);
    wait.Require(writer, 1);
    wait.Require(reader, 1);
    ASSERT_TRUE(wait.Wait(Clock::now() + std::chrono::seconds(10), Never));
  }
  uint32_t mask = 0;
  ASSERT_EQ(dds_get_status_mask(reader.handle(), &mask), DDS_RETCODE_OK);
  EXPECT_EQ(mask, reader_mask);
  ASSERT_EQ(dds_get_status_mask(writer.handle(), &mask), DDS_RETCODE_OK);
  EXPECT_EQ(mask, writer_mask);

  WaitSet waitset(participant);
  waitset.AttachReader(reader.handle());
  swarm_msg_ProcessStatus status{};
  status.robot_id = 7;
  writer.Write(status);
  EXPECT_GT(waitset.Wait(std::chrono::seconds(5)), 0);
  int taken = 0;
  reader.TakeEach([&](const swarm_msg_ProcessStatus& s) { taken += s.robot_id == 7; });
  EXPECT_EQ(taken, 1);
}

}  // namespace
}  // namespace swarm::dds
