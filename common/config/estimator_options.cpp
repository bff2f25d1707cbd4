#include "common/config/estimator_options.h"

namespace swarm::config {

OptionsOrError<Estimator> CreateEstimatorOptions(const Estimator& proto, const FieldLocator& at) {
  FieldChecks check(at, proto);
  check.Positive("initial_sigma_xy_m", proto.initial_sigma_xy_m());
  check.Positive("initial_sigma_theta_rad", proto.initial_sigma_theta_rad());
  check.NonNegative("slip_sigma", proto.slip_sigma());
  check.NonNegative("scale_sigma", proto.scale_sigma());
  check.Positive("imu_sigma_rad", proto.imu_sigma_rad());
  check.InOpenRange("gate_probability", proto.gate_probability(), 0.0, 1.0);
  check.Positive("beacon_sigma_m", proto.beacon_sigma_m());
  check.NonNegative("wheel_scale_sigma", proto.wheel_scale_sigma());
  return check.Result(proto);
}

OptionsOrError<GreedyCi> CreateGreedyCiOptions(const GreedyCi& proto, const FieldLocator& at) {
  FieldChecks check(at, proto);
  check.InRange("correlation_bound", proto.correlation_bound(), 0.0, 1.0);
  return check.Result(proto);
}

OptionsOrError<Centralized> CreateCentralizedOptions(const Centralized& proto,
                                                     const FieldLocator& at) {
  FieldChecks check(at, proto);
  check.NonNegative("wheel_scale_sigma", proto.wheel_scale_sigma());
  return check.Result(proto);
}

}  // namespace swarm::config
