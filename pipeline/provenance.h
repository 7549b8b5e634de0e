// What a bundle-writing command records of itself: bundle.json's provenance.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"

namespace ulr {

// `command` ("ulr reconstruct"), this ulr's version, its inputs as given, the tools that
// made the poses or pixels (tool -> version) and the command's options (a JSON object,
// serialized: each command keeps its own key order).
Provenance CommandProvenance(std::string command, std::vector<std::string> inputs, std::string options_json,
                             std::map<std::string, std::string> versions = {});

// Sets (or replaces) one of the recorded options: what a later stage decided.
void RecordOption(Provenance& provenance, const std::string& key, const nlohmann::json& value);

}  // namespace ulr
