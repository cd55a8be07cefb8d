// `shs pdf`: the density of a sampling mode at given directions.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "common.h"
#include "shs/coefficients.h"
#include "shs/error.h"
#include "shs/file.h"

namespace shs::cli {
namespace {

struct PdfOptions {
  std::string sequences, coeffs, dirs, out;
  SampleMode mode = SampleMode::kExact;
};

// CSV of x,y,z per line; a first line that is not numeric is a header.
void ReadDirections(const std::string& path, std::vector<double>& x, std::vector<double>& y,
                    std::vector<double>& z) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kIo, "cannot read '" + path + "'");
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    double v[3];
    const char* p = line.c_str();
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(p, &end);
      ok = end != p;
      p = end;
      while (*p == ' ' || *p == '\t') ++p;
      if (k < 2) ok = ok && *p++ == ',';
    }
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (!ok || *p != '\0') {
      if (number == 1) continue;  // header
      throw Error(ErrorCode::kInvalidArgument,
                  path + ":" + std::to_string(number) + ": '" + line + "' is not x,y,z");
    }
    x.push_back(v[0]);
    y.push_back(v[1]);
    z.push_back(v[2]);
  }
}

int RunPdf(const PdfOptions& o) {
  if (o.mode == SampleMode::kPaper) {
    throw UsageError(
        "--mode paper: its 'pdf' depends on the basis function a sample came "
        "from, so it has no value at a bare direction");
  }
  const auto set = SequenceSet::Load(o.sequences);
  const Density density(set, ReadCoefficients(o.coeffs), o.mode);
  std::vector<double> x, y, z;
  ReadDirections(o.dirs, x, y, z);
  std::vector<double> pdf(x.size());
  if (o.mode == SampleMode::kExact) {
    density.TargetPDF(x, y, z, pdf);
  } else {
    density.ProposalPDF(x, y, z, pdf);
  }
  AtomicFile file(o.out);
  std::fprintf(file.stream(), "x,y,z,pdf\n");
  for (size_t k = 0; k < x.size(); ++k) {
    std::fprintf(file.stream(), "%.9g,%.9g,%.9g,%.9g\n", x[k], y[k], z[k], pdf[k]);
  }
  file.Commit();
  return 0;
}

}  // namespace

Command AddPdfCommand(CLI::App& parent) {
  auto o = std::make_shared<PdfOptions>();
  CLI::App* app = parent.add_subcommand("pdf", "Density of a sampling mode at given directions");
  app->add_option("--sequences", o->sequences, "Baked .shseq file")->required();
  app->add_option("--coeffs", o->coeffs, "Coefficient file")->required();
  app->add_option("--dirs", o->dirs, "CSV of unit directions x,y,z")->required();
  AddChoice(app, "--mode", o->mode, ModeNames(), "exact (f+/Z+) or mixture (g/W)");
  app->add_option("--out", o->out, "Output CSV x,y,z,pdf")->required();
  return {app, [o] { return RunPdf(*o); }};
}

}  // namespace shs::cli
