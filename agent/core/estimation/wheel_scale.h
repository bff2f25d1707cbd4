#pragma once

namespace swarm::estimation {

// How a filter carries the terrain's systematic wheel-scale errors b_left, b_right (ground
// travel = encoder travel * (1 + b), b ~ N(0, sigma^2), constant over a run).
enum class WheelScaleStates {
  // None: the filter holds the pose alone, and a white process noise has to stand in for the
  // bias (MotionNoiseOptions::scale_sigma).
  kNone,
  // Schmidt consider states: their cross-covariances with the pose are kept, so P covers the
  // bias, but they get no gain: the estimate stays that of a pose-only filter.
  kConsider,
  // Estimated: part of the state, corrected like the pose. The odometry is then scaled by the
  // estimate before it is integrated (see PredictMotion's `wheel_scale_error`).
  kEstimate,
};

}  // namespace swarm::estimation
