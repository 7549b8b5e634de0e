// Object masks as datasets ship them: where a photo's mask is (the naming conventions
// in use, tried in a fixed order) and what it says (inside or outside, thresholded).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "io/image/image.h"

namespace ulr {

// How a mask file is named after its photo IMG_1.JPG, in the order FindMask tries them.
enum class MaskNaming {
  kColmap,       // IMG_1.JPG.png: COLMAP's mask_path layout
  kSameName,     // IMG_1.JPG: the photo's own file name (in another folder)
  kStem,         // IMG_1.png, IMG_1.jpg, ...: the stem with any image extension
  kMaskSuffix,   // IMG_1_mask.png, IMG_1_mask.jpg, ...: the common _mask suffix
};

// "NAME.png (COLMAP's layout)" and so on, for summaries and errors.
std::string DescribeMaskNaming(MaskNaming naming);
// Every convention, in lookup order, for an error that none was found.
std::string MaskNamingsTried(const std::string& image_name);

struct FoundMask {
  std::filesystem::path file;
  MaskNaming naming = MaskNaming::kColmap;
};

// The mask of `image_name` (a path below the photo folder, as COLMAP names images) in
// `masks`, by the first convention that names an existing file. Extensions match in
// lower or upper case (.png, .PNG). Given the photo's own file, never that file (masks
// and photos may share a folder).
std::optional<FoundMask> FindMask(const std::filesystem::path& masks, const std::string& image_name,
                                  const std::filesystem::path& photo = {});

// FindMask's file, or ulr::Error naming the mask folder and the names tried.
std::filesystem::path RequireMask(const std::filesystem::path& masks, const std::string& image_name);

// A mask as one channel of 0 (background) and 1 (object): the first channel thresholded
// at 50%, so JPEG's ringing around 0 and 255 and anti-aliased edges decide nothing.
// Throws ulr::Error naming the file when it does not decode.
Image ReadMask(const std::filesystem::path& file);

// The fraction of a mask's border pixels (the outermost row and column on each side)
// that are object. An object photographed whole leaves the border background: a mask
// mostly object there is probably inverted (white background).
double BorderObjectFraction(const Image& mask);

// The fraction of all pixels that are object.
double ObjectFraction(const Image& mask);

}  // namespace ulr
