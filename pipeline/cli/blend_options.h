// The blending and GPU options every command that renders a lumigraph shares (render,
// eval, bench, view), parsed straight into the typed settings.
#pragma once

#include <CLI/CLI.hpp>

#include "render/lumigraph/blend_settings.h"

namespace ulr::cli {

void AddBlendOptions(CLI::App* command, BlendSettings& blend, LumigraphLoadOptions& load);

}  // namespace ulr::cli
