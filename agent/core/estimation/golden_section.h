#pragma once

namespace swarm::estimation {

// Minimum of a unimodal `cost` on [low, high] by golden section, one new evaluation per
// iteration, until the bracket is below `tolerance` (about 20 evaluations for 1e-4).
template <typename Cost>
double MinimizeUnimodal(const Cost& cost, double low, double high, double tolerance) {
  constexpr double kInversePhi = 0.6180339887498949;
  double x1 = high - kInversePhi * (high - low);
  double x2 = low + kInversePhi * (high - low);
  double f1 = cost(x1);
  double f2 = cost(x2);
  for (int iteration = 0; iteration < 100 && high - low > tolerance; ++iteration) {
    if (f1 < f2) {
      high = x2;
      x2 = x1;
      f2 = f1;
      x1 = high - kInversePhi * (high - low);
      f1 = cost(x1);
    } else {
      low = x1;
      x1 = x2;
      f1 = f2;
      x2 = low + kInversePhi * (high - low);
      f2 = cost(x2);
    }
  }
  return f1 < f2 ? x1 : x2;
}

}  // namespace swarm::estimation
