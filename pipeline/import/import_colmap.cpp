#include "pipeline/import/import_colmap.h"

#include <sstream>
#include <chrono>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/colmap/colmap_model.h"
#include "io/core/atomic_directory.h"
#include "io/core/error.h"
#include "io/core/paths.h"
#include "io/ply/ply.h"
#include "pipeline/import/photo_bundle.h"
#include "pipeline/provenance.h"

namespace ulr {
namespace fs = std::filesystem;

void ImportColmapOptions::Check() const {
  if (sparse.empty() || images.empty() || output.empty()) {
    throw Error("import-colmap: a sparse model, an image folder and an output are required");
  }
  if (mesh.empty()) {
    throw Error("import-colmap: --mesh is required (building a proxy from the sparse points is "
                "`ulr reconstruct`'s job)");
  }
  if (!fs::is_directory(images)) ThrowIn(images, "not an image folder");
  if (!masks.empty() && !fs::is_directory(masks)) ThrowIn(masks, "not a mask folder");
  if (holdout_every < 0 || holdout_every == 1) {
    throw Error("--holdout-every: 0 (none) or at least 2 (one in N photos held out)");
  }
  if (max_size < 0) throw Error("--max-size: must be >= 0");
  appearance.Check();
}

ImportSummary RunImportColmap(const ImportColmapOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  ThrowIfMisplaced({{"the output", options.output}},
                   {{"the model", options.sparse}, {"--images", options.images}, {"--mesh", options.mesh},
                    {"--masks", options.masks}});
  const ColmapModel model = ReadColmapModel(options.sparse);
  if (model.images.empty()) ThrowIn(options.sparse, "the model has no registered images");
  ColmapBundleInputs inputs{&model, options.images, options.masks, ReadPly(options.mesh),
                            options.holdout_every, options.max_size};
  if (inputs.mesh.faces.empty()) ThrowIn(options.mesh, "mesh has no faces (a proxy surface is required)");
  const Provenance provenance = CommandProvenance(
      "ulr import-colmap", {options.sparse.string(), options.images.string(), options.mesh.string()},
      nlohmann::json{{"holdout_every", options.holdout_every}, {"max_size", options.max_size},
                     {"masks", options.masks.string()}}.dump());
  AtomicDirectory out(options.output, {options.force, {kBundleFileName}});
  const Bundle bundle = WriteBundleFromColmap(inputs, out.staging(), provenance);
  const std::string appearance = AdjustBundleAppearance(out.staging(), options.appearance).result.Describe();
  ImportSummary summary{out.destination(), static_cast<int>(bundle.views.size()),
                        static_cast<int>(bundle.heldout_views.size()),
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), appearance};
  out.Commit();
  return summary;
}

std::string FormatImportSummary(const ImportSummary& s) {
  std::ostringstream out;
  out << "wrote " << s.output.string() << ": " << s.views << " views, " << s.heldout << " held out, in "
      << s.seconds << " s\n";
  if (!s.appearance.empty()) out << "  appearance: " << s.appearance << "\n";
  return out.str();
}

}  // namespace ulr
