#include "proposal/kernel_grid.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <utility>

#include "numerics/quadrature.h"
#include "shs/error.h"
#include "shs/lobes.h"
#include "simd/rows.h"
#include "validate.h"

namespace shs::detail {
namespace {

// P_0..P_n at t, by the three-term recurrence.
void Legendre(int n, double t, std::span<double> p) {
  p[0] = 1;
  if (n >= 1) p[1] = t;
  for (int l = 2; l <= n; ++l) p[l] = ((2 * l - 1) * t * p[l - 1] - (l - 1) * p[l - 2]) / l;
}

double Window(KernelWindow window, int l, int n) {
  const double pi = std::numbers::pi;
  switch (window) {
    case KernelWindow::kBox:
      return 1;
    case KernelWindow::kFejer:
      return 1 - static_cast<double>(l) / (n + 1);
    case KernelWindow::kJackson: {
      // The Jackson damping of the kernel polynomial method.
      const double a = pi / (n + 2);
      return ((n + 2 - l) * std::cos(a * l) + std::sin(a * l) / std::tan(a)) / (n + 2);
    }
  }
  return 1;
}

}  // namespace

double MixtureValue(const ZonalKernel& kernel, std::span<const Vector3d> centres,
                    std::span<const double> a, const Vector3d& w) {
  double s = 0;
  for (size_t j = 0; j < centres.size(); ++j) {
    const Vector3d& mu = centres[j];
    s += a[j] * kernel(std::clamp(w.x * mu.x + w.y * mu.y + w.z * mu.z, -1.0, 1.0));
  }
  return s;
}

double MixtureMass(const ZonalKernel& kernel, std::span<const double> a) {
  double s = 0;
  for (double v : a) s += std::fabs(v);
  return s * kernel.Mass();
}

ZonalKernel::ZonalKernel(int root_degree, KernelWindow window)
    : root_degree_(root_degree), window_(window) {
  if (root_degree < 0) Fail(ErrorCode::kInvalidArgument, "ZonalKernel", "negative root degree");
  const int n = root_degree, m = 2 * n;
  root_.resize(n + 1);
  for (int l = 0; l <= n; ++l)
    root_[l] = Window(window, l, n) * (2 * l + 1) / (4 * std::numbers::pi);
  // k_l = (2l + 1) / 2 int K P_l: the integrand has degree <= 2 m, so m + 1 Gauss points are
  // exact.
  const GaussLegendreRule rule = GaussLegendre(m + 1);
  legendre_.assign(m + 1, 0.0);
  std::vector<double> p(m + 1);
  for (size_t q = 0; q < rule.nodes.size(); ++q) {
    Legendre(m, rule.nodes[q], p);
    double root = 0;
    for (int l = 0; l <= n; ++l) root += root_[l] * p[l];
    for (int l = 0; l <= m; ++l)
      legendre_[l] += rule.weights[q] * root * root * p[l] * (2 * l + 1) / 2;
  }
}

double ZonalKernel::operator()(double t) const {
  double k;
  Evaluate(1, &t, &k);
  return k;
}

void ZonalKernel::Evaluate(size_t n, const double* t, double* out) const {
  // q(t) by Clenshaw's recurrence for the Legendre series, then squared; lanes side by side
  // (plain multiplies and adds, as one at a time: the compiler may vectorize, not reassociate).
  constexpr size_t kLanes = 64;
  double b1[kLanes], b2[kLanes];
  for (size_t begin = 0; begin < n; begin += kLanes) {
    const size_t count = std::min(kLanes, n - begin);
    const double* x = t + begin;
    for (size_t k = 0; k < count; ++k) b1[k] = b2[k] = 0;
    for (int l = root_degree_; l >= 1; --l) {
      const double alpha = (2.0 * l + 1) / (l + 1), beta = -static_cast<double>(l + 1) / (l + 2);
      const double c = root_[l];
      for (size_t k = 0; k < count; ++k) {
        const double b = c + alpha * x[k] * b1[k] + beta * b2[k];
        b2[k] = b1[k];
        b1[k] = b;
      }
    }
    for (size_t k = 0; k < count; ++k) {
      const double q = root_[0] + x[k] * b1[k] - 0.5 * b2[k];
      out[begin + k] = q * q;
    }
  }
}

double ZonalKernel::Bound() const { return (*this)(1.0) * (1 + kLobeBoundPadding); }

double ZonalKernel::FunkHecke(int l) const {
  return 4 * std::numbers::pi * legendre_[l] / (2 * l + 1);
}

KernelGrid::KernelGrid(int degree, ZonalKernel kernel, int order)
    : degree_(degree), kernel_(std::move(kernel)) {
  const int top = kernel_.degree();
  if (degree < 0 || top < degree) {
    Fail(ErrorCode::kInvalidArgument, "KernelGrid",
         "degree " + std::to_string(degree) + " needs a kernel of at least that degree, not " +
             std::to_string(top));
  }
  SetLambdas();
  // h K has degree degree + top in mu: Gauss-Legendre in z and equispaced azimuths exact there.
  if (order <= 0) order = degree + top;
  ring_size_ = order + 1;
  const double pi = std::numbers::pi, step = 2 * pi / ring_size_;
  PlaceRings(order / 2 + 1, step);
  TabulateAzimuths(step);
}

void KernelGrid::SetLambdas() {
  const int top = kernel_.degree();
  lambda_.resize(static_cast<size_t>(top) + 1);
  inverse_lambda_.resize(static_cast<size_t>(degree_) + 1);
  for (int l = 0; l <= top; ++l) {
    lambda_[l] = kernel_.FunkHecke(l);
    if (l > degree_) continue;
    if (!(lambda_[l] > 0)) {
      Fail(ErrorCode::kInvalidArgument, "KernelGrid",
           "the kernel's lambda_" + std::to_string(l) + " is " + Format(lambda_[l]) +
               ": densities of degree " + std::to_string(degree_) + " are not its mixtures");
    }
    inverse_lambda_[l] = 1 / lambda_[l];
  }
}

void KernelGrid::PlaceRings(int count, double step) {
  const int top = kernel_.degree();
  const GaussLegendreRule rule = GaussLegendre(count);
  std::vector<double> basis(static_cast<size_t>(BasisCount(top)));
  for (size_t r = 0; r < rule.nodes.size(); ++r) {
    const double z = rule.nodes[r], s = std::sqrt(std::max(0.0, 1 - z * z));
    ring_z_.push_back(z);
    ring_weight_.push_back(rule.weights[r] * step);
    EvalBasisReference<double>(Domain::kSphere, top, std::acos(z), 0.0, basis);
    for (int l = 0; l <= top; ++l) {
      for (int m = 0; m <= l; ++m) theta_.push_back(basis[BasisIndex(l, m)]);
    }
    // Alternate rings shifted by half a step: a more even spread at no cost to exactness.
    const double shift = (r % 2 == 1) ? step / 2 : 0;
    for (int m = 0; m <= top; ++m) {
      shift_cos_.push_back(std::cos(m * shift));
      shift_sin_.push_back(std::sin(m * shift));
    }
    for (int k = 0; k < ring_size_; ++k) {
      const double phi = k * step + shift;
      centres_.push_back({s * std::cos(phi), s * std::sin(phi), z});
    }
  }
}

void KernelGrid::TabulateAzimuths(double step) {
  const int top = kernel_.degree();
  // Rows cos m phi_k (m <= L), then sin m phi_k, over k; and by azimuth, cos then sin, m <= M.
  for (int part = 0; part < 2; ++part) {
    for (int m = 0; m <= degree_; ++m) {
      for (int k = 0; k < ring_size_; ++k) {
        synthesis_.push_back(part == 0 ? std::cos(m * k * step) : std::sin(m * k * step));
      }
    }
  }
  for (int k = 0; k < ring_size_; ++k) {
    for (int part = 0; part < 2; ++part) {
      for (int m = 0; m <= top; ++m) {
        analysis_.push_back(part == 0 ? std::cos(m * k * step) : std::sin(m * k * step));
      }
    }
  }
}

std::vector<double> KernelGrid::Deconvolve(std::span<const double> c) const {
  std::vector<double> h(c.size());
  for (int l = 0; l <= degree_; ++l) {
    for (int m = -l; m <= l; ++m) h[BasisIndex(l, m)] = c[BasisIndex(l, m)] * inverse_lambda_[l];
  }
  return h;
}

void KernelGrid::RingAmplitudes(int r, const double* v, std::span<double> sc, std::span<double> ss,
                                std::span<double> amplitudes) const {
  const int top = kernel_.degree(), bands = degree_ + 1;
  const size_t per_ring = static_cast<size_t>(top + 1) * (top + 2) / 2;
  const double* th = &theta_[r * per_ring];
  const double* shift_cos = &shift_cos_[static_cast<size_t>(r) * (top + 1)];
  const double* shift_sin = &shift_sin_[static_cast<size_t>(r) * (top + 1)];
  std::fill(sc.begin(), sc.end(), 0.0);
  std::fill(ss.begin(), ss.end(), 0.0);
  for (int l = 0; l <= degree_; ++l) {
    const double* t = th + static_cast<size_t>(l) * (l + 1) / 2;
    const double* centre = v + BasisIndex(l, 0);
    for (int m = 0; m <= l; ++m) sc[m] += t[m] * centre[m];
    for (int m = 1; m <= l; ++m) ss[m] += t[m] * centre[-m];
  }
  // At phi_k + d: cos m phi_k (sc cos md + ss sin md) + sin m phi_k (ss cos md - sc sin md).
  for (int m = 0; m < bands; ++m) {
    amplitudes[m] = sc[m] * shift_cos[m] + ss[m] * shift_sin[m];
    amplitudes[bands + m] = ss[m] * shift_cos[m] - sc[m] * shift_sin[m];
  }
}

// The trigonometric halves of both transforms, most of the work, are Highway row combinations
// (simd/rows.h); the Legendre halves run over m innermost, which the compiler vectorizes.
void KernelGrid::Weights(std::span<const double> c, std::span<double> a, double* positive) const {
  CheckSize("KernelGrid::Weights", "c", c.size(), static_cast<size_t>(BasisCount(degree_)));
  CheckSize("KernelGrid::Weights", "a", a.size(), static_cast<size_t>(centre_count()));
  const int size = ring_size_, bands = degree_ + 1;
  const std::vector<double> h = Deconvolve(c);
  // Per ring, the values of h (and of f) at its azimuths.
  const int fields = positive != nullptr ? 2 : 1;
  std::vector<double> sc(bands), ss(bands), amplitudes(2 * static_cast<size_t>(bands));
  std::vector<double> row(2 * static_cast<size_t>(size));
  double sum = 0;
  for (int r = 0; r < rings(); ++r) {
    for (int field = 0; field < fields; ++field) {
      RingAmplitudes(r, field == 0 ? h.data() : c.data(), sc, ss, amplitudes);
      simd::RowCombination(2 * static_cast<size_t>(bands), static_cast<size_t>(size),
                           amplitudes.data(), synthesis_.data(),
                           &row[static_cast<size_t>(field) * size]);
    }
    double* ring = &a[static_cast<size_t>(r) * size];
    for (int k = 0; k < size; ++k) ring[k] = ring_weight_[r] * row[k];
    if (positive != nullptr) {
      double part = 0;
      for (int k = 0; k < size; ++k) part += std::max(row[static_cast<size_t>(size) + k], 0.0);
      sum += ring_weight_[r] * part;
    }
  }
  if (positive != nullptr) *positive = sum;
}

void KernelGrid::Coefficients(std::span<const double> a, std::span<double> out) const {
  const int top = kernel_.degree(), size = ring_size_, bands = top + 1;
  CheckSize("KernelGrid::Coefficients", "a", a.size(), static_cast<size_t>(centre_count()));
  CheckSize("KernelGrid::Coefficients", "out", out.size(), static_cast<size_t>(BasisCount(top)));
  const size_t per_ring = static_cast<size_t>(top + 1) * (top + 2) / 2;
  std::fill(out.begin(), out.end(), 0.0);
  std::vector<double> sums(2 * static_cast<size_t>(bands)), rc(bands), rs(bands);
  const double* sc = sums.data();
  const double* ss = sums.data() + bands;
  for (int r = 0; r < rings(); ++r) {
    const double* th = &theta_[r * per_ring];
    const double* ring = &a[static_cast<size_t>(r) * size];
    // sum_k a_k cos m phi_k and sum_k a_k sin m phi_k, azimuth by azimuth.
    simd::RowCombination(static_cast<size_t>(size), 2 * static_cast<size_t>(bands), ring,
                         analysis_.data(), sums.data());
    // The same at phi_k + d: cos m (phi_k + d) = cos m phi_k cos md - sin m phi_k sin md, ...
    const double* shift_cos = &shift_cos_[static_cast<size_t>(r) * bands];
    const double* shift_sin = &shift_sin_[static_cast<size_t>(r) * bands];
    for (int m = 0; m < bands; ++m) {
      rc[m] = shift_cos[m] * sc[m] - shift_sin[m] * ss[m];
      rs[m] = shift_cos[m] * ss[m] + shift_sin[m] * sc[m];
    }
    for (int l = 0; l <= top; ++l) {
      const double* t = th + static_cast<size_t>(l) * (l + 1) / 2;
      double* centre = out.data() + BasisIndex(l, 0);
      for (int m = 0; m <= l; ++m) centre[m] += t[m] * rc[m];
      for (int m = 1; m <= l; ++m) centre[-m] += t[m] * rs[m];
    }
  }
  for (int l = 0; l <= top; ++l) {
    for (int m = -l; m <= l; ++m) out[BasisIndex(l, m)] *= lambda_[l];
  }
}

double KernelGrid::Evaluate(std::span<const double> a, const Vector3d& w) const {
  return MixtureValue(kernel_, centres_, a, w);
}

double KernelGrid::ProposalMass(std::span<const double> a) const { return MixtureMass(kernel_, a); }

}  // namespace shs::detail

namespace shs::detail {

KernelFrame FrameAbout(const Vector3d& n) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1 / (sign + n.z), b = n.x * n.y * a;
  return {{1 + sign * n.x * n.x * a, sign * b, -sign * n.x}, {b, sign + n.y * n.y * a, -n.y}, n};
}

ZonalKernel ProposalKernel(int degree) {
  return ZonalKernel(KernelRootDegree(degree), KernelWindow::kBox);
}

namespace {

// One slot per degree: built under its own once_flag, so that building L = 32 does not hold
// up a density of L = 4; the map itself is guarded only while slots are looked up.
class KernelCache {
 public:
  static KernelCache& Instance() {
    static KernelCache cache;
    return cache;
  }

  const KernelTable& Get(int degree) {
    Slot* slot;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::unique_ptr<Slot>& s = slots_[degree];
      if (!s) s = std::make_unique<Slot>();
      slot = s.get();
    }
    // A throwing build leaves the flag unset: the next call tries again.
    std::call_once(slot->once, [&] { slot->table = Build(degree); });
    return *slot->table;
  }

 private:
  struct Slot {
    std::once_flag once;
    std::unique_ptr<const KernelTable> table;
  };

  static std::unique_ptr<const KernelTable> Build(int degree) {
    KernelGrid grid(degree, ProposalKernel(degree));
    // Order L, but no coarser than the full grid's or 12 (below that it misses a fifth of W).
    const int top = grid.kernel().degree();
    KernelGrid coarse(degree, ProposalKernel(degree), std::max(degree, std::min(degree + top, 12)));
    std::vector<KernelFrame> frames;
    frames.reserve(grid.centres().size());
    for (const Vector3d& mu : grid.centres()) frames.push_back(FrameAbout(mu));
    return std::make_unique<const KernelTable>(
        KernelTable{degree, std::move(grid), std::move(coarse), std::move(frames)});
  }

  std::mutex mutex_;
  std::map<int, std::unique_ptr<Slot>> slots_;
};

}  // namespace

const KernelTable& GetKernelTable(int degree) {
  constexpr const char* kWhere = "GetKernelTable";
  if (degree < 0) Fail(ErrorCode::kInvalidArgument, kWhere, "negative degree");
  if (degree > kMaxKernelDegree) {
    Fail(ErrorCode::kUnsupported, kWhere,
         "degree " + std::to_string(degree) + " exceeds the kernel proposal's maximum " +
             std::to_string(kMaxKernelDegree));
  }
  return KernelCache::Instance().Get(degree);
}

}  // namespace shs::detail
