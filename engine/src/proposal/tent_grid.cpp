#include "proposal/tent_grid.h"

#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "proposal/ring_synthesis.h"

namespace shs::detail {
namespace {

// The nodes' synthesis, per domain, degree and ring count, made once and kept.
const RingSynthesis& NodeSynthesis(Domain domain, int degree, int rings) {
  static std::mutex mutex;
  static std::map<std::tuple<Domain, int, int>, std::unique_ptr<const RingSynthesis>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[{domain, degree, rings}];
  if (!entry) {
    std::vector<double> u(static_cast<size_t>(rings) + 1), phi(2 * static_cast<size_t>(rings));
    for (size_t i = 0; i < u.size(); ++i) u[i] = static_cast<double>(i) / rings;
    for (size_t j = 0; j < phi.size(); ++j) {
      phi[j] = 2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(phi.size());
    }
    entry = std::make_unique<const RingSynthesis>(domain, degree, u, phi);
  }
  return *entry;
}

}  // namespace

void TentNodeValues(Domain domain, int degree, int rings, std::span<const double> coeffs,
                    std::span<double> out) {
  NodeSynthesis(domain, degree, rings).Evaluate(coeffs, out);
  for (double& value : out) value = std::max(value, 0.0);
}

}  // namespace shs::detail
