#include "pipeline/eval/reference_views.h"

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/image/image.h"

namespace ulr {
namespace fs = std::filesystem;

std::vector<ReferenceView> ReferenceViews(const fs::path& bundle_dir, const fs::path& reference,
                                          const Bundle& bundle, const Similarity3* reference_from_world) {
  std::vector<ReferenceView> views;
  if (reference.empty()) {
    for (const BundleView& v : bundle.heldout_views) {
      views.push_back({{v.name, v.camera, v.cam_from_local},
                       bundle_dir / v.image,
                       v.mask.empty() ? fs::path() : bundle_dir / v.mask});
    }
    if (views.empty()) {
      throw Error(StrCat(bundle_dir.string(),
                         ": no held-out views to score; pass --reference DIR"));
    }
    return views;
  }
  const fs::path model = fs::exists(reference / "colmap") ? reference / "colmap"
                                                                   : reference;
  for (const NamedCamera& c : CamerasFromColmap(model, bundle, reference_from_world)) {
    ReferenceView v{c, {}, {}};
    // The last that exists: an EXR beside a PNG is the exact one.
    std::vector<fs::path> candidates = WithEachPhotoExtension(reference / "images" / c.name);
    candidates.push_back(reference / "images" / (c.name + ".exr"));
    for (const fs::path& candidate : candidates) {
      if (fs::exists(candidate)) v.image = candidate;
    }
    if (v.image.empty()) {
      throw Error(StrCat(reference.string(), ": no image for reference view ", c.name,
                         " in images/"));
    }
    const fs::path mask = reference / "masks" / (c.name + ".png");
    if (fs::exists(mask)) v.mask = mask;
    views.push_back(v);
  }
  return views;
}

}  // namespace ulr
