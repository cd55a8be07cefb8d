// `shs plot`: a PNG of a density and of its samples side by side, on one colour scale, so a
// person sees the fit at a glance (sphere: latitude-longitude, z up, phi = 0 at the left;
// hemisphere: the top view in Lambert's equal-area projection, +y up, as the seed's
// Figure 5). Prints the samples' chi-square test on the usual 16 x 32 grid.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "command.h"
#include "common.h"
#include "shs/coefficients.h"
#include "shs/image.h"
#include "shs/stats.h"

namespace shs::cli {
namespace {

constexpr double kPi = std::numbers::pi;

struct PlotOptions {
  std::string sequences, coeffs, out;
  SampleMode mode = SampleMode::kExact;
  uint64_t count = uint64_t{1} << 20;
  uint64_t stream = 0;
  int width = 512;
  double prune = 0;
  std::string profile;
};

// The pixels of one panel: a direction and a solid angle for each, and the pixel of a
// direction (-1 outside the picture).
class Panel {
 public:
  Panel(Domain domain, int width)
      : hemisphere_(domain == Domain::kHemisphere),
        width_(width),
        height_(hemisphere_ ? width : width / 2) {}

  int width() const { return width_; }
  int height() const { return height_; }

  // False for pixels outside the hemisphere's disk.
  bool Direction(int x, int y, Vector3d& w, double& solid_angle) const {
    if (!hemisphere_) {
      const double theta0 = kPi * y / height_, theta1 = kPi * (y + 1) / height_;
      const double theta = 0.5 * (theta0 + theta1), phi = 2 * kPi * (x + 0.5) / width_;
      w = {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
      solid_angle = (std::cos(theta0) - std::cos(theta1)) * 2 * kPi / width_;
      return true;
    }
    const double u = 2 * (x + 0.5) / width_ - 1, v = 1 - 2 * (y + 0.5) / height_;
    const double r2 = u * u + v * v;
    if (r2 > 1) return false;
    const double z = 1 - r2, s = std::sqrt(std::max(0.0, 1 - z * z)), r = std::sqrt(r2);
    w = r > 0 ? Vector3d{s * u / r, s * v / r, z} : Vector3d{0, 0, 1};
    solid_angle = 2 * kPi * (4.0 / (width_ * height_)) / kPi;  // equal-area: disk = 2 pi sr
    return true;
  }

  int PixelOf(const Vector3d& w) const {
    if (!hemisphere_) {
      const double theta = std::acos(std::clamp(w.z, -1.0, 1.0));
      double phi = std::atan2(w.y, w.x);
      if (phi < 0) phi += 2 * kPi;
      const int x = std::min(width_ - 1, static_cast<int>(phi / (2 * kPi) * width_));
      const int y = std::min(height_ - 1, static_cast<int>(theta / kPi * height_));
      return y * width_ + x;
    }
    if (w.z < 0) return -1;
    const double s = std::sqrt(w.x * w.x + w.y * w.y), r = std::sqrt(std::max(0.0, 1 - w.z));
    const double u = s > 0 ? r * w.x / s : 0, v = s > 0 ? r * w.y / s : 0;
    const int x = std::clamp(static_cast<int>((u + 1) / 2 * width_), 0, width_ - 1);
    const int y = std::clamp(static_cast<int>((1 - v) / 2 * height_), 0, height_ - 1);
    return y * width_ + x;
  }

 private:
  bool hemisphere_;
  int width_, height_;
};

// A perceptual ramp from black through purple and orange to pale yellow (after "inferno").
std::array<uint8_t, 3> Colour(double t) {
  static constexpr double kStops[6][3] = {{0, 0, 4},     {40, 11, 84},  {101, 21, 110},
                                          {159, 42, 99}, {212, 72, 66}, {252, 255, 164}};
  t = std::clamp(t, 0.0, 1.0) * 5;
  const int i = std::min(4, static_cast<int>(t));
  const double f = t - i;
  std::array<uint8_t, 3> c;
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<uint8_t>(std::lround(kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k])));
  }
  return c;
}

// About the most samples one stream draws before a lobe's pool wraps: a lobe of weight w_k
// receives w_k / W of the draws, and exact mode draws W / Z+ per sample.
double SamplesBeforeWrap(const Density& density) {
  const double per_sample = density.mode() == SampleMode::kExact ? 1 / density.Acceptance() : 1;
  double most = std::numeric_limits<double>::infinity();
  for (const Density::Lobe& lobe : density.lobes()) {
    const double share = lobe.weight / density.NormalizedProposalMass() * per_sample;
    most = std::min(most, static_cast<double>(density.set().lobe(lobe.stored).samples) / share);
  }
  return most;
}

// The profile's knobs, where no option set them.
void ApplyProfile(PlotOptions& o, const CLI::App& app) {
  if (o.profile.empty()) return;
  const Profile profile = FindProfile(o.profile);
  if (app.count("--mode") == 0 && profile.mode) o.mode = *profile.mode;
  if (app.count("--prune") == 0 && profile.prune) o.prune = *profile.prune;
}

// The default count: 2^20 samples, fewer where the pools hold fewer (9 tenths of the expected
// limit, for the spread of the draws), but no fewer than 2^14.
void FitCountToPools(const Density& density, uint64_t& count) {
  constexpr double kMost = 1 << 20, kLeast = 1 << 14;
  const double fit = std::floor(0.9 * SamplesBeforeWrap(density));
  if (fit < kMost) {
    count = static_cast<uint64_t>(std::max(fit, kLeast));
    std::fprintf(stderr,
                 "plot: %llu samples, as this set's pools hold about %.0f without "
                 "repeats (--count to choose)\n",
                 static_cast<unsigned long long>(count), fit / 0.9);
  }
}

// Per pixel of a panel: the density of the mode's samples and the samples' histogram as a
// density, the pixel's solid angle, and whether it is in the picture.
struct PanelValues {
  std::vector<double> target, drawn, solid;
  std::vector<bool> inside;
};

// The density of the mode's samples at every pixel (the histogram left at zero).
PanelValues DensityAtPixels(const Panel& panel, const Density& density) {
  const int w = panel.width(), h = panel.height();
  PanelValues v;
  v.target.assign(static_cast<size_t>(w) * h, 0.0);
  v.drawn.assign(v.target.size(), 0.0);
  v.solid.assign(v.target.size(), 0.0);
  v.inside.assign(v.target.size(), false);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      Vector3d d;
      double omega;
      const size_t k = static_cast<size_t>(y) * w + x;
      if (!panel.Direction(x, y, d, omega)) continue;
      v.inside[k] = true;
      v.solid[k] = omega;
      v.target[k] = density.PDF(d);
    }
  }
  return v;
}

// The histogram of `directions` over the pixels, as a density: counts over N and solid angle.
void BinSamples(const Panel& panel, const std::vector<Vector3d>& directions, PanelValues& v) {
  for (const Vector3d& d : directions) {
    const int k = panel.PixelOf(d);
    if (k >= 0 && v.inside[k]) v.drawn[k] += 1;
  }
  for (size_t k = 0; k < v.drawn.size(); ++k) {
    if (v.inside[k]) v.drawn[k] /= static_cast<double>(directions.size()) * v.solid[k];
  }
}

// The PNG: the density (left) and the histogram (right) on the density's colour scale, a
// grey gap between them.
void SavePanels(const std::string& path, const Panel& panel, const PanelValues& v) {
  const int w = panel.width(), h = panel.height();
  const double top = *std::max_element(v.target.begin(), v.target.end());
  constexpr int kGap = 8;
  const int total_width = 2 * w + kGap;
  std::vector<uint8_t> rgb(3 * static_cast<size_t>(total_width) * h, 40);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t k = static_cast<size_t>(y) * w + x;
      if (!v.inside[k]) continue;
      for (int side = 0; side < 2; ++side) {
        const auto c = Colour((side == 0 ? v.target[k] : v.drawn[k]) / top);
        std::copy(c.begin(), c.end(),
                  &rgb[3 * (static_cast<size_t>(y) * total_width + x + side * (w + kGap))]);
      }
    }
  }
  SavePng(path, total_width, h, rgb);
}

// Pearson's test of the samples against the density of their mode (exact: the target, else the
// proposal), on 16 x 32 equal-area cells.
ChiSquareResult TestSamples(Domain domain, const Density& density, SampleMode mode,
                            const std::vector<Vector3d>& directions) {
  const DirectionGrid grid{domain, 16, 32};
  const auto expected = ExpectedCounts(
      grid,
      [&](size_t n, const double* x, const double* y, const double* z, double* out) {
        if (mode == SampleMode::kExact) {
          density.TargetPDF({x, n}, {y, n}, {z, n}, {out, n});
        } else {
          density.ProposalPDF({x, n}, {y, n}, {z, n}, {out, n});
        }
      },
      static_cast<double>(directions.size()));
  return PearsonChiSquare(Histogram(grid, directions), expected);
}

int RunPlot(PlotOptions o, const CLI::App& app) {
  ApplyProfile(o, app);
  if (o.mode == SampleMode::kPaper) {
    throw UsageError("--mode paper has no density to draw (its \"pdf\" is not one)");
  }
  const auto set = SequenceSet::Load(o.sequences);
  const Density density(set, ReadCoefficients(o.coeffs), o.mode, o.prune);
  if (app.count("--count") == 0) FitCountToPools(density, o.count);
  const Panel panel(set->domain(), o.width);
  PanelValues values = DensityAtPixels(panel, density);
  // One stream, on every thread: it walks each pool once before reusing any sample.
  std::vector<DirectionSample<double>> samples(o.count);
  Sampler sampler(set, o.stream);
  sampler.SampleParallel<double>(density, samples);
  std::vector<Vector3d> directions;
  directions.reserve(samples.size());
  for (const auto& s : samples) directions.push_back({s.x, s.y, s.z});
  BinSamples(panel, directions, values);
  SavePanels(o.out, panel, values);
  const ChiSquareResult chi = TestSamples(set->domain(), density, o.mode, directions);
  std::printf(
      "plot: %s mode, %llu samples (%llu pool wraps); chi-square %.1f on %d degrees "
      "of freedom, p = %.3g (16 x 32 equal-area cells) -> %s\n",
      SampleModeName(o.mode), static_cast<unsigned long long>(o.count),
      static_cast<unsigned long long>(sampler.counters().wraps), chi.statistic, chi.dof,
      chi.p_value, o.out.c_str());
  WarnRepeats("plot", sampler.counters(), sampler.BusiestPool(), *set, o.count);
  return 0;
}

}  // namespace

Command AddPlotCommand(CLI::App& parent) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* app = parent.add_subcommand(
      "plot", "PNG of a density (left) and a histogram of its samples (right)");
  app->add_option("--sequences", o->sequences, "Baked .shseq file")->required();
  app->add_option("--coeffs", o->coeffs, "Coefficient file")->required();
  AddChoice(app, "--mode", o->mode, ModeNames(), "Sampling mode");
  app->add_option("--count", o->count,
                  "Number of samples (default 2^20, or fewer where the set's pools would wrap)")
      ->check(Integer())
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 32))
      ->capture_default_str();
  app->add_option("--stream", o->stream, "Stream id")->check(Integer());
  app->add_option("--width", o->width, "Width of each panel in pixels")
      ->check(Integer())
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--profile", o->profile,
                  "A profile (fast, balanced, exact, or a .json path) for --mode, --prune; "
                  "options given win");
  app->add_option("--prune", o->prune, "Drop lobes below this share of W (as shs sample)")
      ->check(Real())
      ->check(CLI::Range(0.0, 0.999999))
      ->capture_default_str();
  app->add_option("--out", o->out, "Output PNG file")->required();
  return {app, [o, app] { return RunPlot(*o, *app); }};
}

}  // namespace shs::cli
