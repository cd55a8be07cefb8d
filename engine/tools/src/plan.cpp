#include "shs/plan.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "proposal/choice.h"
#include "shs/error.h"
#include "shs/file.h"
#include "shs/lobes.h"
#include "validate.h"

namespace shs {
namespace {

// Bytes a baked set spends (sequence_format.h): a 64-byte record per lobe, and per sample
// its skip byte plus a share of the checkpoints (24 bytes every 4096) and escapes.
constexpr double kBytesPerSample = 1.006;
constexpr double kBytesPerLobe = 64;
constexpr double kHeaderBytes = 128;

std::string LobeItem(LobeId id) {  // "l:m+" as ParseLobeSpec reads it
  return std::to_string(BasisDegree(id.index)) + ":" + std::to_string(BasisOrder(id.index)) +
         (id.sign == Sign::kPositive ? "+" : "-");
}

void CheckOptions(const PlanOptions& o) {
  constexpr const char* kWhere = "MakePlan";
  if (o.budget_bytes < 1024) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "budget " + std::to_string(o.budget_bytes) + " bytes is below 1024");
  }
  if (!(o.samples_per_vector > 0) || !std::isfinite(o.samples_per_vector)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "samples per vector " + detail::Format(o.samples_per_vector) + " is not positive");
  }
  if (!(o.prune >= 0 && o.prune < 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "prune threshold " + detail::Format(o.prune) + " is outside [0, 1)");
  }
  if (!(o.energy > 0 && o.energy <= 1)) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 "energy share " + detail::Format(o.energy) + " is outside (0, 1]");
  }
  if (o.mode != SampleMode::kMixture && o.mode != SampleMode::kExact) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "plans are for mixture or exact mode");
  }
  if (std::ranges::find(kPlanProposals, o.proposal) == kPlanProposals.end()) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere,
                 std::string("proposal ") + ProposalName(o.proposal) +
                     ": plans bake lobes, so they are for lobes, tent or auto");
  }
  detail::CheckCallerNs(kWhere, o.caller_ns);
  if (o.proposal == Proposal::kTent && o.mode != SampleMode::kMixture) {
    detail::Fail(ErrorCode::kInvalidArgument, kWhere, "the tent proposal is for mixture mode");
  }
}

// Each band's sum of c^2 over the scene, as a share of the largest band's. Squares of
// coefficients up to DBL_MAX overflow double: summed in long double (the degree depends only
// on the shares).
std::vector<double> BandShares(SceneReader& scene, std::vector<double>& c) {
  std::vector<long double> sums(static_cast<size_t>(scene.degree() + 1), 0.0L);
  while (scene.Next(c)) {
    for (int l = 0; l <= scene.degree(); ++l) {
      for (int m = -l; m <= l; ++m) {
        const long double v = c[BasisIndex(l, m)];
        sums[l] += v * v;
      }
    }
  }
  const long double largest = *std::max_element(sums.begin(), sums.end());
  std::vector<double> band(sums.size(), 0.0);
  for (size_t l = 0; l < sums.size(); ++l) {
    band[l] = largest > 0 ? static_cast<double>(sums[l] / largest) : 0.0;
  }
  return band;
}

// The options, domain and degree of the plan (the scene's, or truncated to keep o.energy),
// from a first reading of the scene (to its end only when truncating).
Plan PlanHeader(const std::string& scene_path, const PlanOptions& o) {
  Plan plan;
  plan.samples_per_vector = o.samples_per_vector;
  plan.mode = o.mode;
  plan.proposal = o.proposal;
  plan.prune = o.prune;
  plan.budget_bytes = o.budget_bytes;
  plan.seed = o.seed;
  plan.generator = o.generator;
  {
    SceneReader scene = SceneReader::Open(scene_path);
    plan.domain = scene.domain();
    plan.scene_degree = plan.degree = scene.degree();
    if (o.energy < 1) {
      std::vector<double> c;
      plan.degree = DegreeForEnergy(BandShares(scene, c), o.energy, &plan.energy_kept);
    }
  }
  if (plan.degree > kMaxLobeDegree) {
    detail::Fail(ErrorCode::kUnsupported, "MakePlan",
                 "degree " + std::to_string(plan.degree) + " is above what can be baked (" +
                     std::to_string(kMaxLobeDegree) + "); plan with --energy below 1");
  }
  return plan;
}

// weight[i] = |c_i| times the mass of lobe i's sign (0 for a zero coefficient and a negative
// c_0, which has no lobe); returns their sum, W.
double LobeWeights(const std::vector<double>& c, const std::vector<LobeMoments>& moments,
                   std::vector<double>& weight) {
  double total = 0;
  for (size_t i = 0; i < weight.size(); ++i) {
    const bool none = c[i] == 0 || (i == 0 && c[i] < 0);
    weight[i] =
        none ? 0 : std::fabs(c[i]) * moments[i].Mass(c[i] > 0 ? Sign::kPositive : Sign::kNegative);
    total += weight[i];
  }
  return total;
}

// Whether a mixture-mode Density of c (normalized, pruned, of lobe mass W) samples the tent:
// kAuto's prediction on the same inputs (int f stands in for Z+ unless c_0 <= 0, as there).
bool UsesTent(const Plan& plan, const PlanOptions& o, const std::vector<double>& c,
              double lobe_mass) {
  if (o.proposal != Proposal::kAuto) return o.proposal == Proposal::kTent;
  const double estimate = c[0] > 0 ? c[0] * std::sqrt(DomainArea(plan.domain))
                                   : IntegratePositivePart(plan.domain, plan.degree, c);
  return detail::TentPredictedBetter(GetProposalCosts(), plan.degree, o.samples_per_vector,
                                     lobe_mass, estimate, o.caller_ns);
}

// Adds the expected draws of the plan's next vector c (truncated to the plan's degree here)
// to draws[2 i] (lobe i positive) and draws[2 i + 1] (negative); returns the share of its W
// that pruning dropped.
double AddVectorDraws(Plan& plan, const PlanOptions& o, const std::vector<LobeMoments>& moments,
                      std::vector<double>& c, std::vector<double>& weight,
                      std::vector<double>& draws) {
  const size_t n = weight.size();
  c.resize(n);
  const std::string which = "MakePlan: vector " + std::to_string(plan.vectors);
  // Draws do not depend on a vector's scale: take it out, so that 1e300 cannot overflow.
  double largest = 0;
  for (double v : c) largest = std::max(largest, std::fabs(v));
  if (largest > 0) {
    for (double& v : c) v /= largest;
  }
  const double total = LobeWeights(c, moments, weight);
  if (!(total > 0) || !std::isfinite(total)) {
    throw Error(ErrorCode::kInvalidArgument, which + " has no positive lobe");
  }
  double kept = 0, dropped = 0;
  for (size_t i = 0; i < n; ++i) {
    if (weight[i] > 0 && weight[i] < o.prune * total) {
      dropped += weight[i];
      weight[i] = 0;
      c[i] = 0;
    }
    kept += weight[i];
  }
  if (o.mode == SampleMode::kMixture && UsesTent(plan, o, c, kept)) {
    draws[0] += o.samples_per_vector;  // every draw's uniforms from Y_0^0+
    ++plan.tent_vectors;
    return dropped / total;
  }
  // Expected draws per unit of weight: S / W (mixture) or S / Z+ (exact).
  double per_weight = o.samples_per_vector / kept;
  if (o.mode == SampleMode::kExact) {
    const double positive = IntegratePositivePart(plan.domain, plan.degree, c);
    if (!(positive > 0)) throw Error(ErrorCode::kInvalidArgument, which + " is nowhere positive");
    per_weight = o.samples_per_vector / positive;
  }
  for (size_t i = 0; i < n; ++i) {
    if (weight[i] > 0) draws[2 * i + (c[i] > 0 ? 0 : 1)] += weight[i] * per_weight;
  }
  return dropped / total;
}

// The drawn lobes' pools: the budget's samples split in proportion to draws (at least
// o.min_samples each), as candidates through each lobe's acceptance.
void SizeLobes(const std::vector<double>& draws, const std::vector<LobeMoments>& moments,
               const PlanOptions& o, Plan& plan) {
  double total_draws = 0;
  size_t drawn = 0;
  for (double d : draws) {
    total_draws += d;
    drawn += d > 0;
  }
  const double samples =
      std::max(1.0, (static_cast<double>(o.budget_bytes) - kHeaderBytes - kBytesPerLobe * drawn) /
                        kBytesPerSample);
  const double area = DomainArea(plan.domain);
  for (size_t slot = 0; slot < draws.size(); ++slot) {
    if (draws[slot] <= 0) continue;
    LobePlan lobe;
    lobe.id = {static_cast<int>(slot / 2), slot % 2 == 0 ? Sign::kPositive : Sign::kNegative};
    lobe.draws = draws[slot];
    const LobeMoments& m = moments[slot / 2];
    const double acceptance = m.Mass(lobe.id.sign) / (m.Bound(lobe.id.sign) * area);
    const double wanted = std::max<double>(o.min_samples, samples * lobe.draws / total_draws);
    lobe.candidates = static_cast<uint64_t>(std::min(std::ceil(wanted / acceptance), 0x1p39));
    lobe.samples = static_cast<double>(lobe.candidates) * acceptance;
    plan.lobes.push_back(lobe);
  }
}

}  // namespace

double Plan::total_draws() const {
  double d = 0;
  for (const LobePlan& l : lobes) d += l.draws;
  return d;
}

double Plan::total_samples() const {
  double s = 0;
  for (const LobePlan& l : lobes) s += l.samples;
  return s;
}

int DegreeForEnergy(const std::vector<double>& band_energy, double energy, double* kept) {
  double total = 0;
  for (double e : band_energy) total += e;
  double sum = 0;
  for (size_t l = 0; l < band_energy.size(); ++l) {
    sum += band_energy[l];
    // A share a rounding error short of the target still counts as reaching it.
    if (sum >= energy * total * (1 - 1e-12) || l + 1 == band_energy.size()) {
      if (kept) *kept = total > 0 ? sum / total : 1;
      return static_cast<int>(l);
    }
  }
  if (kept) *kept = 1;
  return 0;
}

Plan MakePlan(const std::string& scene_path, const PlanOptions& o) {
  CheckOptions(o);
  Plan plan = PlanHeader(scene_path, o);
  const size_t n = static_cast<size_t>(BasisCount(plan.degree));
  const std::vector<LobeMoments> moments = GetLobeMoments(plan.domain, plan.degree);
  std::vector<double> c, draws(2 * n, 0.0), weight(n);
  SceneReader scene = SceneReader::Open(scene_path);
  double pruned = 0;
  while (scene.Next(c)) {
    pruned += AddVectorDraws(plan, o, moments, c, weight, draws);
    ++plan.vectors;
  }
  if (plan.vectors == 0) {
    throw Error(ErrorCode::kInvalidArgument, "MakePlan: scene '" + scene_path + "' has no vectors");
  }
  plan.pruned_fraction = pruned / static_cast<double>(plan.vectors);
  SizeLobes(draws, moments, o, plan);
  return plan;
}

void SavePlan(const Plan& p, const std::string& path) {
  AtomicFile file(path);
  std::FILE* f = file.stream();
  std::fprintf(f, "shs-plan 1\n");
  std::fprintf(f, "domain %s\ndegree %d\nscene_degree %d\nenergy_kept %.17g\n",
               DomainName(p.domain), p.degree, p.scene_degree, p.energy_kept);
  std::fprintf(f, "vectors %llu\nsamples_per_vector %.17g\nmode %s\nprune %.17g\n",
               static_cast<unsigned long long>(p.vectors), p.samples_per_vector,
               SampleModeName(p.mode), p.prune);
  std::fprintf(f, "proposal %s\ntent_vectors %llu\n", ProposalName(p.proposal),
               static_cast<unsigned long long>(p.tent_vectors));
  std::fprintf(f, "pruned_fraction %.17g\nbudget_bytes %llu\nseed %llu\ngenerator %s\n",
               p.pruned_fraction, static_cast<unsigned long long>(p.budget_bytes),
               static_cast<unsigned long long>(p.seed), GeneratorKindName(p.generator));
  std::fprintf(f, "# expected turns through every pool: %.4g\n", p.turns());
  for (const LobePlan& l : p.lobes) {
    std::fprintf(f, "lobe %s candidates %llu draws %.17g\n", LobeItem(l.id).c_str(),
                 static_cast<unsigned long long>(l.candidates), l.draws);
  }
  file.Commit();
}

namespace {

// Plan fields read as doubles, checked before any conversion (an out-of-range one is
// undefined behaviour).
constexpr double kMaxWhole = 0x1p53;  // every integer up to here is exact in a double
constexpr int kMaxSceneDegree = 1000;

template <class Bad>
uint64_t Whole(const Bad& bad, const std::string& key, double value, double max) {
  if (!(value >= 0 && value <= max && value == std::floor(value))) {
    bad(key + " " + detail::Format(value) + " is not a whole number in [0, " + detail::Format(max) +
        "]");
  }
  return static_cast<uint64_t>(value);
}

template <class Bad>
double Fraction(const Bad& bad, const std::string& key, double value, bool closed) {
  if (!(value >= 0 && (closed ? value <= 1 : value < 1))) {
    bad(key + " " + detail::Format(value) + " is outside [0, 1" + (closed ? "]" : ")"));
  }
  return value;
}

// LoadPlan's reader: the plan so far, and the line it is on, which its errors name.
class PlanReader {
 public:
  explicit PlanReader(const std::string& path) : path_(path) {}

  void Read(const std::string& line) {
    ++number_;
    if (line.empty() || line[0] == '#') return;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (!header_) {
      int version = 0;
      words >> version;
      if (key != "shs-plan" || version != 1)
        Bad("not an shs plan (the first line must be 'shs-plan 1')");
      header_ = true;
      return;
    }
    if (key == "lobe") {
      Lobe(words, line);
      return;
    }
    std::string value;
    words >> value;
    if (!words) Bad("'" + key + "' has no value");
    Setting(key, value);
  }

  Plan Finish() {
    if (!header_) throw Error(ErrorCode::kInvalidArgument, path_ + ": empty, not an shs plan");
    if (p_.lobes.empty()) {
      throw Error(ErrorCode::kInvalidArgument, path_ + ": the plan has no lobes");
    }
    return std::move(p_);
  }

 private:
  [[noreturn]] void Bad(const std::string& what) const {
    throw Error(ErrorCode::kInvalidArgument, path_ + ":" + std::to_string(number_) + ": " + what);
  }

  // "lobe l:m+ candidates N draws D", after the degree it must fit.
  void Lobe(std::istringstream& words, const std::string& line) {
    std::string item, k1, k2;
    uint64_t candidates = 0;
    double draws = 0;
    words >> item >> k1 >> candidates >> k2 >> draws;
    if (!words || k1 != "candidates" || k2 != "draws" || !have_degree_)
      Bad("bad lobe line '" + line + "'");
    std::vector<LobeId> ids;
    try {
      ids = ParseLobeSpec(item, p_.degree);
    } catch (const Error& e) {
      Bad(e.what());
    }
    if (ids.size() != 1 || (item.back() != '+' && item.back() != '-'))
      Bad("'" + item + "' is not one lobe");
    if (candidates == 0 || candidates > (uint64_t{1} << 39))
      Bad("candidates " + std::to_string(candidates) + " out of range");
    for (const LobePlan& other : p_.lobes) {
      if (other.id == ids[0]) Bad("lobe " + item + " planned twice");
    }
    if (!(draws >= 0 && std::isfinite(draws))) Bad("draws of " + item + " out of range");
    LobePlan l;
    l.id = ids[0];
    l.candidates = candidates;
    l.draws = draws;
    const LobeMoments m =
        GetLobeMoments(p_.domain, BasisDegree(l.id.index), BasisOrder(l.id.index));
    l.samples = static_cast<double>(candidates) * m.Mass(l.id.sign) /
                (m.Bound(l.id.sign) * DomainArea(p_.domain));
    p_.lobes.push_back(l);
  }

  void Setting(const std::string& key, const std::string& value) {
    if (key == "domain") {
      if (value != "sphere" && value != "hemisphere") Bad("unknown domain '" + value + "'");
      if (!p_.lobes.empty()) Bad("domain after the lobes it sizes");
      p_.domain = value == "sphere" ? Domain::kSphere : Domain::kHemisphere;
    } else if (key == "mode") {
      const bool mixture = value == SampleModeName(SampleMode::kMixture);
      if (!mixture && value != SampleModeName(SampleMode::kExact)) {
        Bad("unknown mode '" + value + "'");
      }
      p_.mode = mixture ? SampleMode::kMixture : SampleMode::kExact;
    } else if (key == "generator") {
      Generator(value);
    } else if (key == "proposal") {
      PlannedProposal(value);
    } else if (key != "degree" && key != "scene_degree" && key != "energy_kept" &&
               key != "vectors" && key != "samples_per_vector" && key != "prune" &&
               key != "pruned_fraction" && key != "budget_bytes" && key != "seed" &&
               key != "tent_vectors") {
      Bad("unknown key '" + key + "'");
    } else {
      char* end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !std::isfinite(number)) Bad("'" + value + "' is not a finite number");
      Number(key, value, number);
    }
  }

  void PlannedProposal(const std::string& value) {
    for (Proposal q : kPlanProposals) {
      if (value == ProposalName(q)) {
        p_.proposal = q;
        return;
      }
    }
    Bad("unknown proposal '" + value + "'");
  }

  void Generator(const std::string& value) {
    bool found = false;
    for (GeneratorKind g :
         {GeneratorKind::kCounter, GeneratorKind::kXorshiftStep, GeneratorKind::kXorshiftJump}) {
      if (value == GeneratorKindName(g)) {
        p_.generator = g;
        found = true;
      }
    }
    if (!found) Bad("unknown generator '" + value + "'");
  }

  // A numeric key's value, as text and as the double it reads as.
  void Number(const std::string& key, const std::string& value, double number) {
    const auto bad = [this](const std::string& what) { Bad(what); };
    if (key == "degree") {
      if (have_degree_) Bad("degree given twice");
      p_.degree = static_cast<int>(Whole(bad, key, number, kMaxLobeDegree));
      have_degree_ = true;
    } else if (key == "scene_degree") {
      p_.scene_degree = static_cast<int>(Whole(bad, key, number, kMaxSceneDegree));
    } else if (key == "energy_kept") {
      p_.energy_kept = Fraction(bad, key, number, true);
    } else if (key == "vectors") {
      p_.vectors = Whole(bad, key, number, kMaxWhole);
    } else if (key == "samples_per_vector") {
      if (!(number >= 0 && number <= kMaxWhole)) Bad("samples_per_vector out of range");
      p_.samples_per_vector = number;
    } else if (key == "prune") {
      p_.prune = Fraction(bad, key, number, false);
    } else if (key == "pruned_fraction") {
      p_.pruned_fraction = Fraction(bad, key, number, true);
    } else if (key == "budget_bytes") {
      p_.budget_bytes = Whole(bad, key, number, kMaxWhole);
    } else if (key == "tent_vectors") {
      p_.tent_vectors = Whole(bad, key, number, kMaxWhole);
    } else {  // seed: all 64 bits, so not through the double
      errno = 0;
      char* end = nullptr;
      p_.seed = std::strtoull(value.c_str(), &end, 10);
      if (value[0] == '-' || *end != '\0' || errno != 0) Bad("seed " + value + " out of range");
    }
  }

  const std::string& path_;
  size_t number_ = 0;
  bool header_ = false, have_degree_ = false;
  Plan p_;
};

}  // namespace

Plan LoadPlan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, "cannot read plan '" + path + "'");
  PlanReader reader(path);
  for (std::string line; std::getline(in, line);) reader.Read(line);
  return reader.Finish();
}

BakeOptions PlanBakeOptions(const Plan& plan) {
  BakeOptions o;
  o.domain = plan.domain;
  o.degree = plan.degree;
  o.seed = plan.seed;
  o.generator = plan.generator;
  for (const LobePlan& l : plan.lobes) {
    o.lobes.push_back(l.id);
    o.lobe_candidates.push_back(l.candidates);
  }
  return o;
}

}  // namespace shs
