// The surfaces a proxy from points can take, by the names the command line gives them
// (`ulr reconstruct --surface`, `ulr import-psz --surface`).
#pragma once

#include <string>

namespace ulr {

// How the surface is made from the points.
enum class ProxySurface {
  kPoisson,     // poisson_mesher over the points and the hull's fill, clipped to the hull, inner walls added
  kVisibility,  // a Delaunay tetrahedralization of the points labelled by the rays that saw them (and the hull)
  // Poisson's route, with samples of the visibility cut's surface where neither the
  // points nor the hull's fill are: the cut closes openings, Poisson keeps its smoothness
  kVisibilityPoisson,
  // Poisson's and the cut's both (PointProxy::cut): the caller keeps the one the photos
  // prefer (pipeline/eval/proxy_choice.h), since neither is better on every scene
  kAuto,
};
const char* ProxySurfaceName(ProxySurface surface);       // "poisson", "visibility", "visibility-poisson", "auto"
ProxySurface ParseProxySurface(const std::string& name);  // throws ulr::Error naming the choices

}  // namespace ulr
