#include "pipeline/proxy/proxy_surface.h"

#include "io/core/error.h"
#include "io/core/format.h"

namespace ulr {

const char* ProxySurfaceName(ProxySurface surface) {
  switch (surface) {
    case ProxySurface::kVisibility: return "visibility";
    case ProxySurface::kVisibilityPoisson: return "visibility-poisson";
    case ProxySurface::kAuto: return "auto";
    case ProxySurface::kPoisson: break;
  }
  return "poisson";
}

ProxySurface ParseProxySurface(const std::string& name) {
  for (const ProxySurface s : {ProxySurface::kPoisson, ProxySurface::kVisibility, ProxySurface::kVisibilityPoisson,
                               ProxySurface::kAuto}) {
    if (name == ProxySurfaceName(s)) return s;
  }
  throw Error(StrCat("--surface: unknown '", name, "' (auto, poisson, visibility or visibility-poisson)"));
}

}  // namespace ulr
