#pragma once

#include <set>

#include "common/config/field_locator.h"
#include "comms.pb.h"

namespace swarm::config {

// `proto` with its defaults, if every field is within the range idl/comms.proto gives it and
// every robot id it names is one of `robot_ids` (0 where it means any robot). `at` locates the
// comms block.
OptionsOrError<Comms> CreateCommsOptions(const Comms& proto, const std::set<int>& robot_ids,
                                         const FieldLocator& at);

}  // namespace swarm::config
