// The greedy correction's cost per step for k = 0, 1, 5, 20 peer measurements (IMU always
// included): naive (one stacked update) and covariance intersection (one update per peer) in
// the pose-only filter; CI per measurement and with one weight for the step in the agent's
// filter with estimated wheel-scale states.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "agent/core/estimation/pose_ekf.h"
#include "agent/core/estimation/range_bearing.h"

namespace swarm::estimation {
namespace {

std::vector<Measurement> PeerMeasurements(int k, const Pose2& own) {
  std::vector<Measurement> measurements;
  for (int i = 0; i < k; ++i) {
    const double angle = 2.0 * 3.14159 * i / std::max(k, 1);
    const Pose2 peer(own[kX] + 2.0 * std::cos(angle), own[kY] + 2.0 * std::sin(angle), angle);
    PeerSightingInput input;
    input.range_bearing = LinearizeRangeBearing(peer, own).predicted;
    input.sensor_covariance = Eigen::Vector2d(4e-4, 1e-4).asDiagonal();
    input.other_pose = peer;
    input.other_covariance = Eigen::Matrix3d::Identity() * 1e-3;
    measurements.push_back(MakeTargetSideMeasurement(input, own, "peer"));
  }
  return measurements;
}

void BM_NaiveStackedCorrection(benchmark::State& state) {
  const Pose2 own(1.0, 2.0, 0.3);
  const Eigen::Matrix3d P = Eigen::Vector3d(1e-3, 1e-3, 1e-4).asDiagonal();
  std::vector<Measurement> measurements = PeerMeasurements(static_cast<int>(state.range(0)), own);
  measurements.push_back(MakeHeadingMeasurement(0.3, 0.02));
  for (auto _ : state) {
    PoseEkf ekf(own, P);
    benchmark::DoNotOptimize(ekf.Correct(measurements));
  }
}

void BM_CovarianceIntersectionCorrection(benchmark::State& state) {
  const Pose2 own(1.0, 2.0, 0.3);
  const Eigen::Matrix3d P = Eigen::Vector3d(1e-3, 1e-3, 1e-4).asDiagonal();
  const std::vector<Measurement> peers = PeerMeasurements(static_cast<int>(state.range(0)), own);
  const Measurement imu = MakeHeadingMeasurement(0.3, 0.02);
  for (auto _ : state) {
    PoseEkf ekf(own, P);
    ekf.Correct(std::span<const Measurement>(&imu, 1));
    for (const Measurement& m : peers) {
      benchmark::DoNotOptimize(ekf.CorrectBySplitCi(std::span<const Measurement>(&m, 1)));
    }
  }
}

// The agent's filter with estimated wheel-scale states (5 states, what the swarm scenarios
// run), CI as the scenario chooses: one update per peer measurement (the default) or one
// weight for the step (greedy_ci { one_weight_per_step: true }).
void BM_CiWithScaleStates(benchmark::State& state, const CiOptions options) {
  const Pose2 own(1.0, 2.0, 0.3);
  const Eigen::Matrix3d P = Eigen::Vector3d(1e-3, 1e-3, 1e-4).asDiagonal();
  const std::vector<Measurement> peers = PeerMeasurements(static_cast<int>(state.range(0)), own);
  const Measurement imu = MakeHeadingMeasurement(0.3, 0.02);
  for (auto _ : state) {
    PoseEkf ekf(own, P, 0.0125, WheelScaleStates::kEstimate);
    ekf.Correct(std::span<const Measurement>(&imu, 1));
    benchmark::DoNotOptimize(ekf.CorrectBySplitCi(peers, 0.99, options));
  }
}

BENCHMARK(BM_NaiveStackedCorrection)->Arg(0)->Arg(1)->Arg(5)->Arg(20);
BENCHMARK(BM_CovarianceIntersectionCorrection)->Arg(0)->Arg(1)->Arg(5)->Arg(20);
BENCHMARK_CAPTURE(BM_CiWithScaleStates, per_measurement, CiOptions{})
    ->Arg(0)->Arg(1)->Arg(5)->Arg(20);
BENCHMARK_CAPTURE(BM_CiWithScaleStates, one_weight_per_step,
                  CiOptions{.one_weight_per_step = true})
    ->Arg(0)->Arg(1)->Arg(5)->Arg(20);

}  // namespace
}  // namespace swarm::estimation

BENCHMARK_MAIN();
