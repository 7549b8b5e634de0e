// The web viewer's files (pipeline/web/site/: index.html, the JavaScript modules, the
// style sheet), embedded into the executable at build time.
#pragma once

#include <array>
#include <string_view>

namespace ulr {

// The text of pipeline/web/site/NAME. Throws ulr::Error for an unknown name.
std::string_view WebSiteFile(std::string_view name);

// Every file of the site, as `ulr export-web` writes them.
inline constexpr std::array<std::string_view, 5> kWebSiteFiles = {"index.html", "viewer.js", "lumigraph_gl.js",
                                                                   "glb.js", "style.css"};
// The shaders the site compiles (render/shaders/), in shaders/ of the export.
inline constexpr std::array<std::string_view, 10> kWebShaderFiles = {
    "lumigraph_es300.glsl", "lumigraph_weights.glsl", "lumigraph_blend.glsl", "srgb_encode.glsl", "lumigraph_web.frag",
    "lumigraph.vert",
    "lumigraph_depth.vert", "lumigraph_web_depth.frag", "fullscreen.vert", "lumigraph_web_mask.frag"};

}  // namespace ulr
