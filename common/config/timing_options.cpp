#include "common/config/timing_options.h"

namespace swarm::config {

OptionsOrError<Timing> CreateTimingOptions(const Timing& proto, const FieldLocator& at) {
  FieldChecks check(at, proto);
  check.Positive("step_s", proto.step_s());
  check.Positive("rate", proto.rate());
  check.Positive("stall_timeout_s", proto.stall_timeout_s());
  check.Positive("startup_timeout_s", proto.startup_timeout_s());
  return check.Result(proto);
}

OptionsOrError<Monitor> CreateMonitorOptions(const Monitor& proto, const FieldLocator& at) {
  FieldChecks check(at, proto);
  check.Positive("sample_rate_hz", proto.sample_rate_hz());
  return check.Result(proto);
}

}  // namespace swarm::config
