// Fuzzing harnesses, one per parser of untrusted input: each feeds the bytes to the
// parser as a user's file would reach it. A ulr::Error is the expected answer to bad
// input; anything else escaping (std::bad_alloc, a library's exception), a crash, a leak
// or undefined behaviour is a bug, which libFuzzer (-DULR_FUZZ=ON, clang) reports and
// the replay test (every build) checks the committed corpora for.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ulr::fuzz {

int Ply(const uint8_t* data, size_t size);           // PLY, ASCII and binary (meshes, Agisoft point clouds)
int AgisoftXml(const uint8_t* data, size_t size);    // doc.xml of documents, chunks and frames; .psx stubs
int AgisoftPly(const uint8_t* data, size_t size);    // Agisoft tie points and projections (PLY in memory)
int Zip(const uint8_t* data, size_t size);           // zip archives (.psz, nested .zip), members read
int ColmapText(const uint8_t* data, size_t size);    // cameras.txt, images.txt, points3D.txt (split at 0x01)
int ColmapBinary(const uint8_t* data, size_t size);  // the same as .bin
int BundleJson(const uint8_t* data, size_t size);    // bundle.json in a bundle directory
int CameraPath(const uint8_t* data, size_t size);    // a camera path file
int ImageFile(const uint8_t* data, size_t size);     // photos and masks: headers, EXIF, pixels (byte 0: extension)
int Glb(const uint8_t* data, size_t size);           // the proxy as binary glTF (what export-web writes)

struct Harness {
  const char* name;  // its corpus: tests/fuzz/corpus/NAME/
  int (*run)(const uint8_t* data, size_t size);
};

inline std::vector<Harness> Harnesses() {
  return {{"ply", Ply},
          {"agisoft_xml", AgisoftXml},
          {"agisoft_ply", AgisoftPly},
          {"zip", Zip},
          {"colmap_text", ColmapText},
          {"colmap_binary", ColmapBinary},
          {"bundle_json", BundleJson},
          {"camera_path", CameraPath},
          {"image", ImageFile},
          {"glb", Glb}};
}

}  // namespace ulr::fuzz
