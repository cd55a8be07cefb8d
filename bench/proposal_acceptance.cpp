// Exact mode's acceptance Z+ / W for two proposals: the engine's signed lobes,
// g = sum_i |c_i| Y_i^{sign c_i}, and a kernel mixture, g = sum_j |a_j| K(w . mu_j) with
// f = sum_j a_j K(w . mu_j) exactly (peers/kernel_mixture.h), for several kernels, centre
// counts and weights. Prints one markdown table, with the per-degree setup cost (A, A A^T, its
// Cholesky factor) and the per-vector cost of the weights, medians of --repeats runs on a
// steady clock, one thread. Every row is checked: A a = c to 1e-10 relative, the kernel's
// Legendre series >= 0, g >= f on a dense set of directions, and the mixture, evaluated from
// the kernel directly, equal to f at a few directions; a failed check exits 1.
//
//   proposal_acceptance [--quick] [--repeats N] [--irls N] [--max-rows N]
//
//   --quick     L = 4 and 8 only
//   --repeats   timing runs per cost (default 5; 3 for setups and IRLS)
//   --irls      iterations of the L1 weights (default 8)
//   --max-rows  skip kernel-degree variants whose (M + 1)^2 exceeds this (default 1700)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "peers/kernel_mixture.h"
#include "shs/basis.h"
#include "shs/density.h"
#include "shs/lobes.h"

namespace shs::peers {
namespace {

struct Options {
  bool quick = false;
  int repeats = 5;
  int irls = 8;
  int max_rows = 1700;
};

enum class Weights { kMinimumNorm, kMinimumL1 };

struct Variant {
  KernelWindow window = KernelWindow::kBox;
  int extra_degree_percent = 0;  // kernel degree M = L (1 + percent / 100), rounded up to even
  int centres_per_row = 2;       // J = this (M + 1)^2
  Weights weights = Weights::kMinimumNorm;
};

struct TestDensity {
  std::string name;
  std::vector<double> c;
  double positive_mass = 0;  // Z+
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median seconds of `runs` calls.
double Time(int runs, const std::function<void()>& work) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) {
    const auto start = std::chrono::steady_clock::now();
    work();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return Median(t);
}

// W of the signed-lobe proposal: sum_i |c_i| M_{i, sign c_i}.
double SignedLobeMass(int degree, const std::vector<double>& c) {
  const std::vector<LobeMoments> moments = GetLobeMoments(Domain::kSphere, degree);
  double w = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    w += std::fabs(c[i]) * moments[i].Mass(c[i] >= 0 ? Sign::kPositive : Sign::kNegative);
  }
  return w;
}

bool failed = false;
void Check(bool ok, const char* what, int degree, const std::string& row, double value) {
  if (ok) return;
  std::fprintf(stderr, "proposal_acceptance: check failed at L = %d (%s): %s, value %.3g\n", degree,
               row.c_str(), what, value);
  failed = true;
}

// min over a dense set of directions of (g - f) / max |f|, f and g from their SH coefficients
// (g of degree M >= L), and the largest |mixture - f| / max |f| at every 97th direction, the
// mixture evaluated from the kernel directly.
struct Dominance {
  double min_gap = 0, max_direct_error = 0;
};
Dominance CheckDominance(const KernelMixture& mixture, const std::vector<double>& c,
                         const std::vector<double>& a) {
  std::vector<double> abs_a(a.size());
  for (size_t j = 0; j < a.size(); ++j) abs_a[j] = std::fabs(a[j]);
  const std::vector<double> g = mixture.Coefficients(abs_a);
  const int m = mixture.kernel().degree();
  const std::vector<Vector3d> points = FibonacciCentres(20011);
  std::vector<double> y(static_cast<size_t>(BasisCount(m)));
  std::vector<double> fv(points.size()), gv(points.size());
  double peak = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    EvalBasis<double>(Domain::kSphere, m, points[k], y);
    double f = 0, gk = 0;
    for (size_t i = 0; i < c.size(); ++i) f += c[i] * y[i];
    for (size_t i = 0; i < g.size(); ++i) gk += g[i] * y[i];
    fv[k] = f;
    gv[k] = gk;
    peak = std::max(peak, std::fabs(f));
  }
  Dominance d;
  d.min_gap = 1e300;
  for (size_t k = 0; k < points.size(); ++k) {
    d.min_gap = std::min(d.min_gap, (gv[k] - fv[k]) / peak);
    if (k % 97 == 0) {
      d.max_direct_error =
          std::max(d.max_direct_error, std::fabs(mixture.Evaluate(a, points[k]) - fv[k]) / peak);
    }
  }
  return d;
}

// The kernel's Legendre series at 10001 points of [-1, 1], min over K(1).
double MinKernelSeries(const ZonalKernel& kernel) {
  const int m = kernel.degree();
  std::vector<double> p(static_cast<size_t>(m + 1));
  double lowest = 1e300;
  for (int q = 0; q <= 10000; ++q) {
    const double t = -1 + q / 5000.0;
    p[0] = 1;
    if (m >= 1) p[1] = t;
    for (int l = 2; l <= m; ++l) p[l] = ((2 * l - 1) * t * p[l - 1] - (l - 1) * p[l - 2]) / l;
    double s = 0;
    for (int l = 0; l <= m; ++l) s += kernel.legendre()[l] * p[l];
    lowest = std::min(lowest, s);
  }
  return lowest / kernel(1.0);
}

std::string VariantName(const Variant& v, int kernel_degree, int centres) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s^2, M = %d, J = %d (%dx), %s", KernelWindowName(v.window),
                kernel_degree, centres, v.centres_per_row,
                v.weights == Weights::kMinimumNorm ? "A+" : "IRLS");
  return buf;
}

// The variants measured at every degree: box kernels with 1 to 3 centres per row, IRLS
// weights, the smoother windows, and higher kernel degrees.
std::vector<Variant> Variants() {
  std::vector<Variant> variants;
  for (int x : {1, 2, 3}) variants.push_back({KernelWindow::kBox, 0, x, Weights::kMinimumNorm});
  for (int x : {2, 3}) variants.push_back({KernelWindow::kBox, 0, x, Weights::kMinimumL1});
  for (KernelWindow w : {KernelWindow::kFejer, KernelWindow::kJackson}) {
    variants.push_back({w, 0, 2, Weights::kMinimumNorm});
  }
  for (int percent : {50, 100}) {
    variants.push_back({KernelWindow::kBox, percent, 2, Weights::kMinimumNorm});
  }
  return variants;
}

// The densities of one degree, with their Z+, each printed with the signed lobes' acceptance.
std::vector<TestDensity> SignedLobeRows(int degree) {
  std::vector<TestDensity> densities;
  densities.push_back({"heat", HeatLobe(degree, 2.5 * degree, ObliqueAxis())});
  densities.push_back({"random", RandomCoefficients(degree, 8)});
  for (TestDensity& d : densities) {
    d.positive_mass = IntegratePositivePart(Domain::kSphere, degree, d.c);
    const double w = SignedLobeMass(degree, d.c);
    std::printf("| %d | %s | signed lobes | %.4f | | | | |\n", degree, d.name.c_str(),
                d.positive_mass / w);
  }
  return densities;
}

// One kernel-mixture variant at one degree: its setup timed once, then a checked, timed row
// per density. Skipped where its kernel degree's rows exceed --max-rows.
void VariantRows(const Options& o, int degree, const Variant& v,
                 const std::vector<TestDensity>& densities) {
  int m = degree + (degree * v.extra_degree_percent + 99) / 100;
  m += m % 2;
  if (v.extra_degree_percent > 0 && BasisCount(m) > o.max_rows) return;
  const int centres = v.centres_per_row * BasisCount(m);
  const ZonalKernel kernel(m / 2, v.window);
  // J = (M + 1)^2 Fibonacci centres make A A^T ill-conditioned (1e-8 residuals at L = 16).
  const int refinements = v.centres_per_row == 1 ? 2 : 0;
  const std::string name = VariantName(v, m, centres) + (refinements > 0 ? ", 2 refinements" : "");
  Check(MinKernelSeries(kernel) > -1e-12, "kernel series >= 0", degree, name,
        MinKernelSeries(kernel));
  const std::vector<Vector3d> points = FibonacciCentres(centres);
  const int setup_runs = std::min(o.repeats, 3);
  const double setup = Time(setup_runs, [&] { KernelMixture mixture(degree, kernel, points); });
  const KernelMixture mixture(degree, kernel, points);
  for (const TestDensity& d : densities) {
    std::vector<double> a;
    const bool l1 = v.weights == Weights::kMinimumL1;
    const double per_vector = Time(l1 ? std::min(o.repeats, 3) : o.repeats, [&] {
      a = l1 ? mixture.MinimumL1(d.c, o.irls) : mixture.MinimumNorm(d.c, refinements);
    });
    const double residual = mixture.Residual(a, d.c);
    const Dominance dom = CheckDominance(mixture, d.c, a);
    Check(residual < 1e-10, "A a = c", degree, name, residual);
    Check(dom.min_gap > -1e-10, "g >= f", degree, name, dom.min_gap);
    Check(dom.max_direct_error < 1e-9, "sum a_j K = f", degree, name, dom.max_direct_error);
    std::printf("| %d | %s | %s | %.4f | %.1e | %.1e | %.3g | %.3g |\n", degree, d.name.c_str(),
                name.c_str(), d.positive_mass / mixture.ProposalMass(a), residual, dom.min_gap,
                setup * 1e3, per_vector * 1e3);
    std::fflush(stdout);
  }
}

int Run(const Options& o) {
  const std::vector<int> degrees =
      o.quick ? std::vector<int>{4, 8} : std::vector<int>{4, 8, 16, 24};
  const std::vector<Variant> variants = Variants();
  std::printf(
      "| L | density | proposal | acceptance Z+/W | residual | min (g-f)/max f | "
      "setup ms | per vector ms |\n|---|---|---|---|---|---|---|---|\n");
  for (int degree : degrees) {
    const std::vector<TestDensity> densities = SignedLobeRows(degree);
    for (const Variant& v : variants) VariantRows(o, degree, v, densities);
  }
  return failed ? 1 : 0;
}

}  // namespace
}  // namespace shs::peers

int main(int argc, char** argv) {
  shs::peers::Options o;
  for (int k = 1; k < argc; ++k) {
    const bool has_value = k + 1 < argc;
    if (std::strcmp(argv[k], "--quick") == 0) {
      o.quick = true;
    } else if (std::strcmp(argv[k], "--repeats") == 0 && has_value) {
      o.repeats = std::max(1, std::atoi(argv[++k]));
    } else if (std::strcmp(argv[k], "--irls") == 0 && has_value) {
      o.irls = std::max(0, std::atoi(argv[++k]));
    } else if (std::strcmp(argv[k], "--max-rows") == 0 && has_value) {
      o.max_rows = std::atoi(argv[++k]);
    } else {
      std::fprintf(stderr,
                   "proposal_acceptance: unknown option %s\nusage: proposal_acceptance [--quick] "
                   "[--repeats N] [--irls N] [--max-rows N]\n",
                   argv[k]);
      return 2;
    }
  }
  return shs::peers::Run(o);
}
