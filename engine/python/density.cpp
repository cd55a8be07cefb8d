// shs.Density and shs.project: a coefficient vector over a set, its pdfs at numpy directions,
// and coefficients from an environment map.
#include "shs/density.h"

#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "shs/error.h"
#include "shs/image.h"
#include "shs/project.h"

namespace shs::python {
namespace {

constexpr std::array kModes = {SampleMode::kMixture, SampleMode::kExact, SampleMode::kPaper};
constexpr std::array kProposals = {Proposal::kAuto, Proposal::kLobes, Proposal::kKernels,
                                   Proposal::kTent, Proposal::kBound};
constexpr std::array kChannels = {Channel::kLuminance, Channel::kRed, Channel::kGreen,
                                  Channel::kBlue};

// Any real array-like of one axis; its length and values are the engine's to check.
std::vector<double> ReadCoefficients(const py::handle& coeffs) {
  const py::array raw = py::array::ensure(coeffs);
  const char kind = raw ? raw.dtype().kind() : '?';
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error("shs.Density: coeffs must be an array-like of real numbers, not " +
                         (raw ? Str(raw.dtype()) : Str(py::type::of(coeffs).attr("__name__"))));
  }
  if (raw.ndim() != 1) {
    throw py::value_error("shs.Density: coeffs must have one axis, (L+1)^2 entries, not shape " +
                          Str(raw.attr("shape")));
  }
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  return {values.data(), values.data() + values.size()};
}

std::shared_ptr<Density> MakeDensity(const Set& set, const py::handle& coeffs,
                                     const std::string& mode, const std::string& proposal,
                                     double prune, double expected_samples, int tent_rings,
                                     int bound_rings, double caller_ns) {
  DensityOptions options;
  options.mode = ParseName("shs.Density", "mode", mode, SampleModeName, kModes);
  options.proposal = ParseName("shs.Density", "proposal", proposal, ProposalName, kProposals);
  options.prune = prune;
  options.expected_samples = expected_samples;
  options.tent_rings = tent_rings;
  options.bound_rings = bound_rings;
  options.caller_ns = caller_ns;
  const std::vector<double> c = ReadCoefficients(coeffs);
  const py::gil_scoped_release release;
  return std::make_shared<Density>(set.set, c, options);
}

// f, or a pdf, at every direction of `dirs`: an array of its shape without the last axis (a
// float for one direction).
template <typename Evaluate>
py::object PerDirection(const py::handle& dirs, const char* where, Evaluate&& evaluate) {
  const Directions w = ReadDirections(dirs, where);
  std::vector<double> out(w.x.size());
  {
    const py::gil_scoped_release release;
    evaluate(w, out);
  }
  if (w.shape.empty()) return py::float_(out[0]);
  return ToArray(out, w.shape);
}

py::object TargetPDF(const Density& d, const py::handle& dirs,
                     const char* where = "shs.Density.target_pdf") {
  return PerDirection(dirs, where,
                      [&](const Directions& w, auto& out) { d.TargetPDF(w.x, w.y, w.z, out); });
}

py::object ProposalPDF(const Density& d, const py::handle& dirs,
                       const char* where = "shs.Density.proposal_pdf") {
  return PerDirection(dirs, where,
                      [&](const Directions& w, auto& out) { d.ProposalPDF(w.x, w.y, w.z, out); });
}

// The density of this mode's samples: the proposal's in mixture mode, the target's in exact.
py::object PDF(const Density& d, const py::handle& dirs) {
  if (d.mode() == SampleMode::kPaper) {
    throw Error(ErrorCode::kUnsupported,
                "shs.Density.pdf: the paper's pdf depends on the basis function a sample came "
                "from, not on its direction alone");
  }
  return d.mode() == SampleMode::kExact ? TargetPDF(d, dirs, "shs.Density.pdf")
                                        : ProposalPDF(d, dirs, "shs.Density.pdf");
}

py::object Evaluate(const Density& d, const py::handle& dirs) {
  return PerDirection(dirs, "shs.Density.evaluate", [&](const Directions& w, auto& out) {
    for (size_t k = 0; k < out.size(); ++k) out[k] = d.Evaluate({w.x[k], w.y[k], w.z[k]});
  });
}

py::array_t<double> Project(const std::string& path, int degree, const std::string& domain,
                            const std::string& channel) {
  const Domain d = ParseName("shs.project", "domain", domain, DomainName, kDomains);
  const Channel c = ParseName("shs.project", "channel", channel, ChannelName, kChannels);
  std::vector<double> coeffs;
  {
    const py::gil_scoped_release release;
    const Image image = LoadImage(path);
    coeffs = ProjectEquirect(d, degree, image.width, image.height, ImageChannel(image, c));
  }
  return ToArray(coeffs, {static_cast<py::ssize_t>(coeffs.size())});
}

}  // namespace

void RegisterDensity(py::module_& m) {
  py::class_<Density, std::shared_ptr<Density>>(
      m, "Density",
      "f = sum_i c_i Y_i over a sequence set, sampled as f+ / Z+ (mode='exact'), as the "
      "proposal g / W (mode='mixture'), or by the seed paper's formula (mode='paper'). "
      "coeffs: (L+1)^2 reals for the set's degree L, index l(l+1) + m. Immutable; share it "
      "across threads.")
      .def(py::init(&MakeDensity), py::arg("set"), py::arg("coeffs"), py::kw_only(),
           py::arg("mode") = "exact", py::arg("proposal") = "auto", py::arg("prune") = 0.0,
           py::arg("expected_samples") = 256.0, py::arg("tent_rings") = 0,
           py::arg("bound_rings") = 0, py::arg("caller_ns") = 0.0)
      .def("pdf", &PDF, py::arg("dirs"),
           "The density of this mode's samples at dirs (..., 3), per steradian.")
      .def(
          "target_pdf", [](const Density& d, const py::handle& dirs) { return TargetPDF(d, dirs); },
          py::arg("dirs"), "f+ / Z+ at dirs (..., 3).")
      .def(
          "proposal_pdf",
          [](const Density& d, const py::handle& dirs) { return ProposalPDF(d, dirs); },
          py::arg("dirs"), "The proposal's g / W at dirs (..., 3).")
      .def("evaluate", &Evaluate, py::arg("dirs"), "f at dirs (..., 3), unnormalized.")
      .def_property_readonly("mode", [](const Density& d) { return SampleModeName(d.mode()); })
      .def_property_readonly("proposal",
                             [](const Density& d) { return ProposalName(d.proposal()); })
      .def_property_readonly("domain", [](const Density& d) { return DomainName(d.domain()); })
      .def_property_readonly("degree", &Density::degree)
      .def_property_readonly("proposal_mass", &Density::ProposalMass, "W")
      .def_property_readonly(
          "positive_mass",
          [](const Density& d) {
            const py::gil_scoped_release release;  // Z+ may take milliseconds the first time
            return d.PositiveMass();
          },
          "Z+, the integral of f+")
      .def_property_readonly(
          "acceptance",
          [](const Density& d) {
            const py::gil_scoped_release release;
            return d.Acceptance();
          },
          "Z+ / W: exact mode's accepted share of proposal draws")
      .def_property_readonly("pruned_fraction", &Density::pruned_fraction)
      .def_property_readonly("pruned_lobes", &Density::pruned_lobes)
      .def_property_readonly("set", [](const Density& d) { return Set{d.set_ptr()}; })
      .def("__repr__", [](const Density& d) {
        return "<shs.Density " + std::string(DomainName(d.domain())) + " degree " +
               std::to_string(d.degree()) + ", " + SampleModeName(d.mode()) + ", " +
               ProposalName(d.proposal()) + ">";
      });

  m.def("project", &Project, py::arg("path"), py::kw_only(), py::arg("degree"),
        py::arg("domain") = "sphere", py::arg("channel") = "luminance",
        "The SH (or HSH) coefficients of degree `degree` of an equirectangular map (.exr, "
        ".hdr, .png), row 0 at the zenith: a float64 array of (degree+1)^2.");
}

}  // namespace shs::python
