#include "io/image/mask.h"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "io/core/error.h"
#include "io/image/image.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {


bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code error;
  return !b.empty() && fs::equivalent(a, b, error);
}

// `base` + each image extension, lower then upper case: the first that exists.
std::optional<fs::path> WithAnyImageExtension(const fs::path& base, const fs::path& photo) {
  for (const fs::path& candidate : WithEachPhotoExtension(base)) {
    if (fs::is_regular_file(candidate) && !SameFile(candidate, photo)) return candidate;
  }
  return std::nullopt;
}

}  // namespace

std::string DescribeMaskNaming(MaskNaming naming) {
  switch (naming) {
    case MaskNaming::kColmap: return "NAME.png (COLMAP's layout, e.g. IMG_1.JPG.png)";
    case MaskNaming::kSameName: return "the photo's own file name (e.g. IMG_1.JPG)";
    case MaskNaming::kStem: return "the photo's stem with an image extension (e.g. IMG_1.png)";
    case MaskNaming::kMaskSuffix: return "the stem with _mask (e.g. IMG_1_mask.png)";
  }
  return "?";
}

std::string MaskNamingsTried(const std::string& image_name) {
  const fs::path name(image_name);
  const std::string stem = (name.parent_path() / name.stem()).generic_string();
  return StrCat(image_name, ".png, ", image_name, ", ", stem, ".{png,jpg,jpeg,tif,tiff,bmp}, ", stem,
                "_mask.{png,jpg,...}");
}

std::optional<FoundMask> FindMask(const fs::path& masks, const std::string& image_name, const fs::path& photo) {
  const fs::path name(image_name);
  if (fs::path colmap = masks / (image_name + ".png"); fs::is_regular_file(colmap) && !SameFile(colmap, photo)) {
    return FoundMask{colmap, MaskNaming::kColmap};
  }
  if (fs::path same = masks / name; fs::is_regular_file(same) && !SameFile(same, photo)) {
    return FoundMask{same, MaskNaming::kSameName};
  }
  const fs::path stem = masks / name.parent_path() / name.stem();
  if (auto file = WithAnyImageExtension(stem, photo)) return FoundMask{*file, MaskNaming::kStem};
  fs::path suffixed = stem;
  suffixed += "_mask";
  if (auto file = WithAnyImageExtension(suffixed, photo)) return FoundMask{*file, MaskNaming::kMaskSuffix};
  return std::nullopt;
}

fs::path RequireMask(const fs::path& masks, const std::string& image_name) {
  const std::optional<FoundMask> found = FindMask(masks, image_name);
  if (!found) ThrowIn(masks, StrCat("no mask for ", image_name, " (looked for ", MaskNamingsTried(image_name), ")"));
  return found->file;
}

Image ReadMask(const fs::path& file) {
  const Image image = ReadImage(file);
  Image mask(image.width, image.height, 1);
  for (size_t i = 0; i < mask.data.size(); ++i) {
    mask.data[i] = image.data[i * static_cast<size_t>(image.channels)] >= 0.5f ? 1.0f : 0.0f;
  }
  return mask;
}

double BorderObjectFraction(const Image& mask) {
  if (mask.empty()) return 0.0;
  size_t object = 0, border = 0;
  const auto count = [&](int x, int y) {
    object += mask.at(x, y, 0) >= 0.5f;
    ++border;
  };
  for (int x = 0; x < mask.width; ++x) {
    count(x, 0);
    if (mask.height > 1) count(x, mask.height - 1);
  }
  for (int y = 1; y + 1 < mask.height; ++y) {
    count(0, y);
    if (mask.width > 1) count(mask.width - 1, y);
  }
  return static_cast<double>(object) / static_cast<double>(border);
}

double ObjectFraction(const Image& mask) {
  if (mask.empty()) return 0.0;
  size_t object = 0;
  for (size_t i = 0; i < mask.data.size(); i += static_cast<size_t>(mask.channels)) object += mask.data[i] >= 0.5f;
  return static_cast<double>(object) * mask.channels / static_cast<double>(mask.data.size());
}

}  // namespace ulr
