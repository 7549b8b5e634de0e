#include "pipeline/provenance.h"

#include <utility>

namespace ulr {

Provenance CommandProvenance(std::string command, std::vector<std::string> inputs, std::string options_json,
                             std::map<std::string, std::string> versions) {
  Provenance provenance;
  provenance.command = std::move(command);
  provenance.ulr_version = ULR_VERSION;
  provenance.inputs = std::move(inputs);
  provenance.versions = std::move(versions);
  provenance.options_json = std::move(options_json);
  return provenance;
}

void RecordOption(Provenance& provenance, const std::string& key, const nlohmann::json& value) {
  nlohmann::json options = provenance.options_json.empty() ? nlohmann::json::object()
                                                           : nlohmann::json::parse(provenance.options_json);
  options[key] = value;
  provenance.options_json = options.dump();
}

}  // namespace ulr
