#include "common/config/comms_options.h"

namespace swarm::config {
namespace {

constexpr double kMaxDelay_ms = 60000.0;
constexpr double kMaxHistory_s = 60.0;

std::string CheckLinkFaults(const LinkFaults& faults, const FieldLocator& at) {
  FieldChecks check(at, faults);
  check.InRange("loss", faults.loss(), 0.0, 1.0);
  check.NonNegative("burst_length", faults.burst_length());
  check.InRange("latency_ms", faults.latency_ms(), 0.0, kMaxDelay_ms);
  check.InRange("jitter_ms", faults.jitter_ms(), 0.0, kMaxDelay_ms);
  check.NonNegative("max_messages_per_s", faults.max_messages_per_s());
  return check.error();
}

std::string UnknownRobot(int id) {
  return "unknown robot " + std::to_string(id) + " (use the ids of the scenario's robots)";
}

std::string CheckLink(const LinkOverride& link, const std::set<int>& ids, const FieldLocator& at) {
  const auto known = [&](int id) { return id == 0 || ids.count(id) > 0; };
  FieldChecks check(at, link);
  check.Require(known(link.sender()), "sender", UnknownRobot(link.sender()) + " (or 0 for any)");
  check.Require(known(link.receiver()), "receiver",
                UnknownRobot(link.receiver()) + " (or 0 for any)");
  if (check.failed()) return check.error();
  return CheckLinkFaults(link.faults(), at.Nested(link, "faults"));
}

std::string CheckPartition(const Partition& partition, const std::set<int>& ids,
                           const FieldLocator& at) {
  FieldChecks check(at, partition);
  check.NonNegative("start_s", partition.start_s());
  check.Require(partition.end_s() > partition.start_s(), "end_s", "must be > start_s");
  check.Require(partition.group_a_size() > 0, "group_a", "is empty (list at least one robot id)");
  for (int i = 0; i < partition.group_a_size(); ++i) {
    check.Require(ids.count(partition.group_a(i)) > 0, "group_a",
                  UnknownRobot(partition.group_a(i)), i);
  }
  for (int i = 0; i < partition.group_b_size(); ++i) {
    check.Require(ids.count(partition.group_b(i)) > 0, "group_b",
                  UnknownRobot(partition.group_b(i)), i);
  }
  return check.error();
}

std::string CheckDropout(const Dropout& dropout, const std::set<int>& ids, const FieldLocator& at) {
  FieldChecks check(at, dropout);
  check.Require(ids.count(dropout.robot()) > 0, "robot", UnknownRobot(dropout.robot()));
  check.NonNegative("start_s", dropout.start_s());
  check.Require(dropout.end_s() > dropout.start_s(), "end_s", "must be > start_s");
  return check.error();
}

}  // namespace

OptionsOrError<Comms> CreateCommsOptions(const Comms& proto, const std::set<int>& robot_ids,
                                         const FieldLocator& at) {
  std::string error = CheckLinkFaults(proto.faults(), at.Nested(proto, "faults"));
  for (int i = 0; error.empty() && i < proto.link_size(); ++i) {
    error = CheckLink(proto.link(i), robot_ids, at.Nested(proto, "link", i));
  }
  for (int i = 0; error.empty() && i < proto.partition_size(); ++i) {
    error = CheckPartition(proto.partition(i), robot_ids, at.Nested(proto, "partition", i));
  }
  for (int i = 0; error.empty() && i < proto.dropout_size(); ++i) {
    error = CheckDropout(proto.dropout(i), robot_ids, at.Nested(proto, "dropout", i));
  }
  if (error.empty()) {
    FieldChecks check(at, proto);
    check.InRange("history_s", proto.history_s(), 0.0, kMaxHistory_s);
    error = check.error();
  }
  if (!error.empty()) return {std::nullopt, error};
  return {proto, ""};
}

}  // namespace swarm::config
