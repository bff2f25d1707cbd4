#include "monitor/comms_ledger.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

namespace swarm::monitor {
namespace {

swarm_msg_CommsStats Stats(int robot, int64_t step, std::vector<swarm_msg_CommsLink>& links) {
  swarm_msg_CommsStats stats{};
  stats.robot_id = robot;
  stats.step = step;
  stats.replays = step / 10;
  stats.links._buffer = links.data();
  stats.links._length = static_cast<uint32_t>(links.size());
  return stats;
}

TEST(CommsLedger, KeepsTheNewestCountersPerAgentAndSumsThem) {
  std::vector<swarm_msg_CommsLink> old_links = {{2, 10, 5, 0, 0, 0}};
  std::vector<swarm_msg_CommsLink> new_links = {{2, 20, 9, 11, 3, 1}, {3, 20, 0, 20, 2, 0}};
  std::vector<swarm_msg_CommsLink> other = {{1, 20, 1, 0, 0, 0}};
  CommsLedger ledger;
  ledger.Add(Stats(1, 100, new_links));
  ledger.Add(Stats(1, 50, old_links));  // late and older: ignored
  ledger.Add(Stats(2, 100, other));
  const std::string dir = std::filesystem::temp_directory_path() / "swarm-comms-ledger-test";
  std::filesystem::create_directories(dir);
  ASSERT_EQ(ledger.Write(dir), "");
  std::ifstream in(dir + "/comms.json");
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["sent"], 60);
  EXPECT_EQ(json["dropped"], 10);
  EXPECT_EQ(json["delayed"], 31);
  EXPECT_EQ(json["late_fused"], 5);
  EXPECT_EQ(json["too_old"], 1);
  EXPECT_EQ(json["replays"], 20);
  std::ifstream csv(dir + "/comms.csv");
  std::string header, line;
  std::getline(csv, header);
  std::getline(csv, line);
  EXPECT_EQ(line, "1,2,20,9,11,3,1");
}

}  // namespace
}  // namespace swarm::monitor
