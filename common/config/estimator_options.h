#pragma once

#include "common/config/field_locator.h"
#include "estimator.pb.h"

namespace swarm::config {

// Each returns `proto` with its defaults, if every field is within the range
// idl/estimator.proto gives it. `at` locates the block (estimator, greedy_ci, centralized).
OptionsOrError<Estimator> CreateEstimatorOptions(const Estimator& proto, const FieldLocator& at);
OptionsOrError<GreedyCi> CreateGreedyCiOptions(const GreedyCi& proto, const FieldLocator& at);
OptionsOrError<Centralized> CreateCentralizedOptions(const Centralized& proto,
                                                     const FieldLocator& at);

}  // namespace swarm::config
