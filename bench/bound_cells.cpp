// The bound proposal's grid against what it buys: for each degree and ring count R, the cells
// (2 R^2), exact mode's acceptance Z+ / W, the squeeze's share of draws (S+ / W: draws accepted
// without evaluating f) and of accepted samples (S+ / Z+), and the setup (the Density with its
// cells and alias table, then Z+), median of --repeats runs on a steady clock, one thread.
// Densities: the trade's lobe (peers::KernelLobe about the oblique axis) and the mean over 16
// lobes about random axes. Writes markdown to stdout and, with --json, the rows as JSON.
//
//   bound_cells [--quick] [--repeats N] [--json PATH]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "peers/sets.h"
#include "proposal/bound_grid.h"
#include "proposal/proposal.h"
#include "shs/density.h"

namespace shs::peers {
namespace {

volatile double benchmark_sink_ = 0;  // Z+, kept so that it is computed

struct Row {
  int degree, rings;
  double cells, acceptance, squeeze_draws, squeeze_accepted, setup_us, cells_us;
  double mean_acceptance, mean_squeeze;
};

// S+ / W: the squeeze's mass over the bound's.
double SqueezeShare(const Density& d) {
  return d.proposal_density().PositiveLowerBound() / d.proposal_density().mass();
}

Row Measure(int degree, int rings, int repeats) {
  const auto set = BakedSet(Domain::kSphere, degree, GeneratorKind::kCounter, 64, 1);
  DensityOptions o;
  o.mode = SampleMode::kExact;
  o.proposal = Proposal::kBound;
  o.bound_rings = rings;
  const std::vector<double> lobe = KernelLobe(degree, ObliqueAxis());
  std::vector<double> times, cells;
  Row row{degree, rings, 2.0 * rings * rings, 0, 0, 0, 0, 0, 0, 0};
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const Density d(set, lobe, o);
    const auto built = std::chrono::steady_clock::now();
    benchmark_sink_ = d.PositiveMass();
    const auto end = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    cells.push_back(std::chrono::duration<double, std::micro>(built - start).count());
    row.acceptance = d.Acceptance();
    row.squeeze_draws = SqueezeShare(d);
    row.squeeze_accepted = row.squeeze_draws / row.acceptance;
  }
  std::sort(times.begin(), times.end());
  row.setup_us = times[times.size() / 2];
  std::sort(cells.begin(), cells.end());
  row.cells_us = cells[cells.size() / 2];
  const std::vector<Vector3d> axes = RandomAxes(16, 5);
  for (const Vector3d& axis : axes) {
    const Density d(set, KernelLobe(degree, axis), o);
    row.mean_acceptance += d.Acceptance() / static_cast<double>(axes.size());
    row.mean_squeeze += SqueezeShare(d) / static_cast<double>(axes.size());
  }
  return row;
}

void WriteJson(const std::string& path, const std::vector<Row>& rows) {
  std::ofstream out(path);
  out << "[\n";
  for (size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    out << "  {\"degree\": " << r.degree << ", \"rings\": " << r.rings << ", \"cells\": " << r.cells
        << ", \"acceptance\": " << r.acceptance << ", \"squeeze_draws\": " << r.squeeze_draws
        << ", \"squeeze_accepted\": " << r.squeeze_accepted << ", \"setup_us\": " << r.setup_us
        << ", \"cells_us\": " << r.cells_us << ", \"mean_acceptance\": " << r.mean_acceptance
        << ", \"mean_squeeze\": " << r.mean_squeeze << "}" << (k + 1 < rows.size() ? "," : "")
        << "\n";
  }
  out << "]\n";
}

int Main(int argc, char** argv) {
  bool quick = false;
  int repeats = 5;
  std::string json;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc) {
      json = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bound_cells [--quick] [--repeats N] [--json PATH]\n");
      return 2;
    }
  }
  std::vector<Row> rows;
  for (int degree : quick ? std::vector<int>{4, 8} : std::vector<int>{4, 8, 16, 32}) {
    const int least = detail::MinBoundRings(degree), standard = detail::DefaultBoundRings(degree);
    std::vector<int> rings = {least, standard / 4, standard / 2, standard, 2 * standard};
    std::sort(rings.begin(), rings.end());
    rings.erase(std::unique(rings.begin(), rings.end()), rings.end());
    for (int r : rings) {
      if (r < least || r > detail::kMostBoundRings) continue;
      rows.push_back(Measure(degree, r, repeats));
    }
  }
  std::printf(
      "| L | R | cells | acceptance | squeeze / draws | squeeze / accepted | setup us | "
      "of which cells us | 16 random axes: acceptance / squeeze |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %d | %d%s | %.0f | %.3f | %.3f | %.3f | %.0f | %.0f | %.3f / %.3f |\n", r.degree,
                r.rings, r.rings == detail::DefaultBoundRings(r.degree) ? " (default)" : "",
                r.cells, r.acceptance, r.squeeze_draws, r.squeeze_accepted, r.setup_us, r.cells_us,
                r.mean_acceptance, r.mean_squeeze);
  }
  if (!json.empty()) WriteJson(json, rows);
  return 0;
}

}  // namespace
}  // namespace shs::peers

int main(int argc, char** argv) { return shs::peers::Main(argc, argv); }
