#include "agent/core/estimation/motion_model.h"

#include <cmath>

#include "common/geometry/angle.h"

namespace swarm::estimation {
namespace {

// sin(u)/u and its derivative. The arc displacement is written with them,
//   dx = d cos(theta + a/2) sinc(a/2),   dy = d sin(theta + a/2) sinc(a/2),
// which is the exact arc yet has no 0/0 as the turn a goes to zero, so the Jacobians are
// accurate for straight driving too. The series take over where u^2 would cancel.
constexpr double kSeriesBelow = 1e-3;

double Sinc(double u) {
  if (std::abs(u) < kSeriesBelow) return 1.0 - u * u / 6.0 + u * u * u * u / 120.0;
  return std::sin(u) / u;
}

double SincDerivative(double u) {
  if (std::abs(u) < kSeriesBelow) return -u / 3.0 + u * u * u / 30.0;
  return (u * std::cos(u) - std::sin(u)) / (u * u);
}

}  // namespace

MotionPrediction PredictMotion(const Pose2& x, const WheelOdometry& u,
                               const DiffDriveGeometry& geometry, const MotionNoiseOptions& noise,
                               const Eigen::Vector2d& wheel_scale_error) {
  // The encoders' travel, then the ground travel the filter believes in; without a scale
  // estimate they are the same numbers.
  const Eigen::Vector2d encoder_m(geometry.wheel_radius_m * u.left_rad,
                                  geometry.wheel_radius_m * u.right_rad);
  const double left_m = encoder_m[0] * (1.0 + wheel_scale_error[0]);
  const double right_m = encoder_m[1] * (1.0 + wheel_scale_error[1]);
  const double base = geometry.wheel_base_m;

  MotionPrediction prediction;
  prediction.mean = IntegrateDiffDrive(x, left_m, right_m, base);
  prediction.travel_m = encoder_m;

  // d: distance of the centre, a: heading change; both linear in the wheel travels.
  const double d = 0.5 * (left_m + right_m);
  const double a = (right_m - left_m) / base;
  const double mid_heading = x[kTheta] + 0.5 * a;
  const double c = std::cos(mid_heading);
  const double s = std::sin(mid_heading);
  const double sinc = Sinc(0.5 * a);
  const double dsinc = SincDerivative(0.5 * a);

  prediction.F.setIdentity();
  prediction.F(kX, kTheta) = -d * s * sinc;
  prediction.F(kY, kTheta) = d * c * sinc;

  // Partials with respect to (d, a), then the chain rule to (left_m, right_m).
  Eigen::Matrix<double, 3, 2> by_d_a;
  by_d_a << c * sinc, d * 0.5 * (-s * sinc + c * dsinc),  //
      s * sinc, d * 0.5 * (c * sinc + s * dsinc),         //
      0.0, 1.0;
  Eigen::Matrix2d d_a_by_wheels;
  d_a_by_wheels << 0.5, 0.5,  //
      -1.0 / base, 1.0 / base;
  prediction.G = by_d_a * d_a_by_wheels;
  prediction.B = prediction.G * prediction.travel_m.asDiagonal();

  switch (noise.model) {
    case MotionNoiseOptions::Model::kConstant:
      prediction.Q = noise.constant_q.asDiagonal();
      break;
    case MotionNoiseOptions::Model::kWheelSlip: {
      // Slip scales with travel, so a robot at rest gains no uncertainty from its wheels.
      // Random slip is independent per wheel; the terrain's scale error moves both wheels
      // together (fully correlated), so it inflates travel along the heading, not the turn.
      const Eigen::Vector2d travel(left_m, right_m);
      const double slip_sq = noise.slip_sigma * noise.slip_sigma;
      Eigen::Matrix2d wheel_variance =
          noise.scale_sigma * noise.scale_sigma * travel * travel.transpose();
      wheel_variance(0, 0) += slip_sq * left_m * left_m + noise.floor_variance_m2;
      wheel_variance(1, 1) += slip_sq * right_m * right_m + noise.floor_variance_m2;
      prediction.Q = prediction.G * wheel_variance * prediction.G.transpose();
      break;
    }
  }
  return prediction;
}

MotionPrediction PredictVelocityMotion(const Pose2& x, const VelocityOdometry& u,
                                       const VelocityNoiseOptions& noise) {
  const double v = noise.v_gain * u.v_mps;
  const double w = noise.w_gain * u.w_radps;
  const double d = v * u.dt_s;  // travel of the centre
  const double a = w * u.dt_s;  // heading change
  const double mid_heading = x[kTheta] + 0.5 * a;
  const double c = std::cos(mid_heading);
  const double s = std::sin(mid_heading);
  const double sinc = Sinc(0.5 * a);
  const double dsinc = SincDerivative(0.5 * a);

  MotionPrediction prediction;
  prediction.mean = Pose2(x[kX] + d * c * sinc, x[kY] + d * s * sinc, WrapAngle(x[kTheta] + a));
  prediction.F.setIdentity();
  prediction.F(kX, kTheta) = -d * s * sinc;
  prediction.F(kY, kTheta) = d * c * sinc;
  prediction.G << c * sinc, d * 0.5 * (-s * sinc + c * dsinc),  //
      s * sinc, d * 0.5 * (c * sinc + s * dsinc),               //
      0.0, 1.0;

  // Noise of the reported (not the gain-corrected) velocities: what the fit measured.
  const double sigma_v = noise.v_fraction * std::abs(u.v_mps) + noise.v_floor;
  const double sigma_w =
      noise.w_fraction * std::abs(u.w_radps) + noise.w_per_v * std::abs(u.v_mps) + noise.w_floor;
  const Eigen::Vector2d input_variance(sigma_v * sigma_v * u.dt_s, sigma_w * sigma_w * u.dt_s);
  prediction.Q = prediction.G * input_variance.asDiagonal() * prediction.G.transpose();
  return prediction;
}

}  // namespace swarm::estimation
