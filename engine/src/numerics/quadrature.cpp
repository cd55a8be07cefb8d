#include "numerics/quadrature.h"

#include <cmath>
#include <numbers>
#include <string>

#include "shs/error.h"

namespace shs::detail {

// Newton's method on P_n from Tricomi's initial guesses, in long double so that nodes and
// weights are correctly rounded doubles for any practical n.
GaussLegendreRule GaussLegendre(int n) {
  if (n < 1) throw Error(ErrorCode::kInvalidArgument, "GaussLegendre: n = " + std::to_string(n));
  GaussLegendreRule rule;
  rule.nodes.resize(static_cast<size_t>(n));
  rule.weights.resize(static_cast<size_t>(n));
  for (int i = 0; i < (n + 1) / 2; ++i) {
    long double x = std::cos(std::numbers::pi_v<long double> * (i + 0.75L) / (n + 0.5L));
    long double derivative = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      // P_n(x) and P_{n-1}(x) by Bonnet's recurrence.
      long double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (x * p1 - p0) / (x * x - 1);
      const long double dx = p1 / derivative;
      x -= dx;
      if (std::fabs(dx) < 1e-19L) break;
    }
    const long double weight = 2 / ((1 - x * x) * derivative * derivative);
    // Node i is the i-th largest; store ascending, mirrored.
    rule.nodes[static_cast<size_t>(n - 1 - i)] = static_cast<double>(x);
    rule.nodes[static_cast<size_t>(i)] = static_cast<double>(-x);
    rule.weights[static_cast<size_t>(n - 1 - i)] = static_cast<double>(weight);
    rule.weights[static_cast<size_t>(i)] = static_cast<double>(weight);
  }
  if (n % 2 == 1) rule.nodes[static_cast<size_t>(n / 2)] = 0;
  return rule;
}

}  // namespace shs::detail
