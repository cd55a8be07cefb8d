// `shs project`: an equirectangular HDR environment map (OpenEXR or Radiance .hdr) onto SH or
// HSH coefficients, with the projection's error.
#include "shs/project.h"

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "command.h"
#include "common.h"
#include "shs/coefficients.h"
#include "shs/image.h"

namespace shs::cli {
namespace {

struct ProjectOptions {
  std::string image;
  int degree = 8;
  Domain domain = Domain::kSphere;
  Channel channel = Channel::kLuminance;
  std::string out;
};

int RunProject(const ProjectOptions& o) {
  const Image image = LoadImage(o.image);
  const std::vector<float> values = ImageChannel(image, o.channel);
  const std::vector<double> coeffs =
      ProjectEquirect(o.domain, o.degree, image.width, image.height, values);
  const double error =
      ProjectionError(o.domain, o.degree, coeffs, image.width, image.height, values);
  char comment[512];
  std::snprintf(comment, sizeof comment,
                "%s of %s (%d x %d) on %s SH, degree %d: relative L2 error %.4g",
                ChannelName(o.channel), o.image.c_str(), image.width, image.height,
                DomainName(o.domain), o.degree, error);
  SaveCoefficients(o.out, coeffs, comment);
  std::printf("%s\n", comment);
  return 0;
}

}  // namespace

Command AddProjectCommand(CLI::App& parent) {
  auto o = std::make_shared<ProjectOptions>();
  CLI::App* app = parent.add_subcommand(
      "project", "Project an equirectangular HDR map (.exr, .hdr) onto SH coefficients");
  app->add_option("image", o->image, "Equirectangular map: z up, row 0 at the zenith")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--degree", o->degree, "Highest band L")
      ->check(Integer())
      ->check(CLI::Range(0, 128))
      ->required();
  AddChoice(app, "--domain", o->domain, DomainNames(), "SH (sphere) or HSH (hemisphere)");
  AddChoice(app, "--channel", o->channel,
            std::map<std::string, Channel>{{"luminance", Channel::kLuminance},
                                           {"r", Channel::kRed},
                                           {"g", Channel::kGreen},
                                           {"b", Channel::kBlue}},
            "What to project");
  app->add_option("--out", o->out, "Output coefficient file")->required();
  return {app, [o] { return RunProject(*o); }};
}

}  // namespace shs::cli
