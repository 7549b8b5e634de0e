// The GLSL sources in render/shaders/, embedded into the executable at build time.
#pragma once

#include <string_view>

namespace ulr {

// The source of render/shaders/NAME (e.g. "synth_surface.frag"), without a #version
// line. Throws ulr::Error for an unknown name.
std::string_view ShaderSource(std::string_view name);

}  // namespace ulr
