#include "shs/proposal_costs.h"

#include <utility>

#include "flat_json.h"

namespace shs {

ProposalCosts ParseProposalCosts(const std::string& text, const std::string& source) {
  FlatJson json(text, source);
  ProposalCosts c;
  const std::pair<const char*, double*> fields[] = {
      {"draw_ns", &c.draw_ns},
      {"basis_ns", &c.basis_ns},
      {"kernel_draw_ns", &c.kernel_draw_ns},
      {"setup_ns", &c.setup_ns},
      {"setup_unit_ns", &c.setup_unit_ns},
      {"tent_draw_ns", &c.tent_draw_ns},
      {"tent_setup_ns", &c.tent_setup_ns},
      {"tent_setup_unit_ns", &c.tent_setup_unit_ns},
      {"exact_draw_ns", &c.exact_draw_ns},
      {"bound_draw_ns", &c.bound_draw_ns},
      {"bound_setup_ns", &c.bound_setup_ns},
      {"bound_setup_unit_ns", &c.bound_setup_unit_ns}};
  json.ReadObject([&](const std::string& key) {
    if (key == "description") {
      if (!json.AtString()) json.Fail("\"description\" takes a string");
      (void)json.String();
      return;
    }
    for (const auto& [name, value] : fields) {
      if (key != name) continue;
      *value = json.Number();
      if (*value < 0) json.Fail("\"" + key + "\" is negative");
      return;
    }
    json.Fail("unknown key \"" + key + "\"");
  });
  if (!(c.draw_ns > 0)) json.Fail("\"draw_ns\" must be positive");
  return c;
}

ProposalCosts LoadProposalCosts(const std::string& path) {
  return ParseProposalCosts(ReadText(path, "proposal costs"), path);
}

}  // namespace shs
