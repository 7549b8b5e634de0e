#include "io/core/paths.h"

#include "io/core/error.h"

namespace ulr {

namespace fs = std::filesystem;

bool IsInsideFolder(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path in = fs::weakly_canonical(fs::absolute(inner), ec);
  if (ec) return false;
  const fs::path out = fs::weakly_canonical(fs::absolute(outer), ec);
  if (ec) return false;
  return IsLexicallyInside(in, out);
}

bool IsLexicallyInside(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

std::vector<std::string> PlacementProblems(const std::vector<RolePath>& outputs, const std::vector<RolePath>& inputs) {
  std::vector<std::string> problems;
  for (const auto& [output_role, output] : outputs) {
    if (output.empty()) continue;
    for (const auto& [input_role, input] : inputs) {
      if (input.empty()) continue;
      if (IsInsideFolder(output, input)) {
        problems.push_back(StrCat(output.string(), ": ", output_role, " is inside ", input_role, " (", input.string(),
                                  "); put it elsewhere (inputs are never written to)"));
      } else if (IsInsideFolder(input, output)) {
        problems.push_back(StrCat(input.string(), ": ", input_role, " is inside ", output_role, " (", output.string(),
                                  "), which the run writes and replaces"));
      }
    }
  }
  return problems;
}

void ThrowIfMisplaced(const std::vector<RolePath>& outputs, const std::vector<RolePath>& inputs) {
  const std::vector<std::string> problems = PlacementProblems(outputs, inputs);
  if (problems.empty()) return;
  std::string text = problems.front();
  for (size_t i = 1; i < problems.size(); ++i) text += "; " + problems[i];
  throw Error(text);
}

}  // namespace ulr
