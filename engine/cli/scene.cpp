// `shs scene`: join coefficient files into one scene file (shs/scene.h), binary or text.
#include "shs/scene.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "common.h"
#include "shs/coefficients.h"
#include "shs/error.h"

namespace shs::cli {
namespace {

struct SceneCommandOptions {
  std::vector<std::string> inputs;
  Domain domain = Domain::kSphere;
  bool text = false;
  std::string out;
};

int RunScene(const SceneCommandOptions& o) {
  std::unique_ptr<SceneWriter> writer;
  int degree = -1;
  for (const std::string& path : o.inputs) {
    const std::vector<double> c = ReadCoefficients(path);
    if (!writer) {
      degree = CoefficientDegree(c.size());
      writer = std::make_unique<SceneWriter>(o.out, o.domain, degree,
                                             o.text ? SceneFormat::kText : SceneFormat::kBinary);
    } else if (CoefficientDegree(c.size()) != degree) {
      throw Error(ErrorCode::kInvalidArgument, "'" + path + "' has degree " +
                                                   std::to_string(CoefficientDegree(c.size())) +
                                                   ", the scene " + std::to_string(degree));
    }
    writer->Add(c);
  }
  writer->Commit();
  std::fprintf(stderr, "scene: %zu vectors of degree %d -> %s\n", o.inputs.size(), degree,
               o.out.c_str());
  return 0;
}

}  // namespace

Command AddSceneCommand(CLI::App& parent) {
  auto o = std::make_shared<SceneCommandOptions>();
  CLI::App* app = parent.add_subcommand("scene", "Join coefficient files into one scene file");
  app->add_option("inputs", o->inputs, "Coefficient files, one vector each, of one degree")
      ->required()
      ->check(CLI::ExistingFile);
  AddChoice(app, "--domain", o->domain, DomainNames(), "Domain of the vectors");
  app->add_flag("--text", o->text, "Write the text form instead of the binary one");
  app->add_option("--out", o->out, "Output scene file")->required();
  return {app, [o] { return RunScene(*o); }};
}

}  // namespace shs::cli
