#pragma once

#include "common/config/field_locator.h"
#include "timing.pb.h"

namespace swarm::config {

// Each returns `proto` with its defaults, if every field is within the range idl/timing.proto
// gives it. `at` locates the block (timing, monitor).
OptionsOrError<Timing> CreateTimingOptions(const Timing& proto, const FieldLocator& at);
OptionsOrError<Monitor> CreateMonitorOptions(const Monitor& proto, const FieldLocator& at);

}  // namespace swarm::config
