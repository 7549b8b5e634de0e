// The bad-input catalogue: one case per reader and per class of defect that an audit of
// the `ulr` executable found, each run as a user would run it. Every case
// spoils one thing in a copy of a good scene, runs one command and checks that ulr
// exits 1 with a message naming the file (or option) and what is wrong, passes no
// library text through raw, and leaves the disk exactly as it was: inputs byte for
// byte, no output, no staging folder.
//
// Faults other than input live beside their own machinery in cli_test.cpp: a full disk
// (file-size limit, tmpfs), SIGTERM and SIGINT (children, staging), a missing or
// failing COLMAP.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "io/image/image.h"
#include "tests/png_header.h"
#include "tests/run_ulr.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"
#include "tests/zip_writer.h"

namespace {

namespace fs = std::filesystem;
using namespace ulr::testkit;

// Replaces the first match of `pattern` in `file`.
void Edit(const fs::path& file, const std::string& pattern, const std::string& replacement) {
  const std::string text = ReadText(file);
  const std::string edited = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  ASSERT_NE(edited, text) << file << ": no " << pattern;
  WriteText(file, edited);
}

void Truncate(const fs::path& file, size_t bytes) { WriteText(file, ReadText(file).substr(0, bytes)); }

struct Case {
  std::string defect;                         // what is wrong, for the failure message
  std::function<void(const fs::path&)> spoil;  // spoils the scene copy at its argument
  std::string command;                        // ulr arguments: {s} is the scene copy, {out} the output
  std::vector<std::string> expected;          // in the message, each ({s} as above)
};

std::string Substitute(std::string text, const fs::path& scene, const fs::path& out) {
  for (const auto& [token, value] : {std::pair<std::string, std::string>{"{s}", scene.string()}, {"{out}", out.string()}}) {
    for (size_t at; (at = text.find(token)) != std::string::npos;) text.replace(at, token.size(), value);
  }
  return text;
}

const char* const kRender = "-q render {s}/bundle {out} --frames 1 --width 32 --height 24";
const char* const kImportColmap = "-q import-colmap {s}/colmap_gt {out} --images {s}/photos --mesh {s}/mesh_gt.ply";

std::vector<Case> Catalogue() {
  const auto none = [](const fs::path&) {};
  const std::string render = kRender, import_colmap = kImportColmap;
  return {
      // bundle.json
      {"bundle.json cut short", [](const fs::path& s) { Truncate(s / "bundle/bundle.json", 300); }, render,
       {"{s}/bundle/bundle.json: malformed JSON: parse error at line"}},
      {"bundle.json number past double's range",
       [](const fs::path& s) { Edit(s / "bundle/bundle.json", R"("fy": [0-9.]+)", R"("fy": 1e999)"); }, render,
       {"{s}/bundle/bundle.json: malformed JSON: number overflow parsing '1e999' (past the range of a double)"}},
      {"bundle.json width past int (would wrap to 128)",
       [](const fs::path& s) { Edit(s / "bundle/bundle.json", R"("width": 128)", R"("width": 4294967424)"); }, render,
       {"{s}/bundle/bundle.json: views[0].width: out of range (4294967424)"}},
      {"bundle.json negative focal length",
       [](const fs::path& s) { Edit(s / "bundle/bundle.json", R"("fx": [0-9.]+)", R"("fx": -119.5)"); }, render,
       {"{s}/bundle/bundle.json: views[0].fx: focal length must be > 0 (got -119.5)"}},
      {"bundle.json a folder",
       [](const fs::path& s) {
         fs::remove(s / "bundle/bundle.json");
         fs::create_directory(s / "bundle/bundle.json");
       },
       render, {"{s}/bundle/bundle.json: is not a file"}},
      // mesh.ply
      {"mesh.ply cut short", [](const fs::path& s) { Truncate(s / "bundle/mesh.ply", 2000); }, render,
       {"{s}/bundle/mesh.ply: file truncated in element 'vertex'"}},
      {"mesh.ply declares 10^12 vertices",
       [](const fs::path& s) { Edit(s / "bundle/mesh.ply", "element vertex [0-9]+", "element vertex 1000000000000"); },
       render, {"{s}/bundle/mesh.ply: file truncated in element 'vertex': header declares 1000000000000 items"}},
      {"mesh.ply ASCII face index out of range",
       [](const fs::path& s) {
         WriteText(s / "bundle/mesh.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99\n");
       },
       render, {"{s}/bundle/mesh.ply: face 0: vertex index 99 out of range (3 vertices)"}},
      // the bundle's photos
      {"a view's image cut short", [](const fs::path& s) { Truncate(s / "bundle/images/photo_003.png", 500); }, render,
       {"views[3].image: {s}/bundle/images/photo_003.png: PNG chunk 2 (IDAT) declares"}},
      {"a view's image is text", [](const fs::path& s) { WriteText(s / "bundle/images/photo_003.png", "not a picture"); },
       render, {"views[3].image: {s}/bundle/images/photo_003.png: is not a PNG file"}},
      {"a view's image declares 20000x20000 (decompression bomb)",
       [](const fs::path& s) { WritePngHeaderOnly(s / "bundle/images/photo_003.png", 20000, 20000); },
       std::string("--max-image-megapixels 100 ") + kRender,
       {"{s}/bundle/images/photo_003.png: declares 20000x20000 pixels (400.0 MP), more than the limit of 100.0 MP"}},
      // camera paths
      {"camera path frame without its width",
       [](const fs::path& s) {
         WriteText(s / "path.json", R"({"format": "ulr-camera-path", "version": 1, "frames": [{"name": "a"}]})");
       },
       render + " --cameras {s}/path.json", {"{s}/path.json: frames[0].width: missing"}},
      {"camera path not JSON", [](const fs::path& s) { WriteText(s / "path.json", "{\"frames\": [1e999]}"); },
       render + " --cameras {s}/path.json", {"{s}/path.json: malformed JSON: number overflow"}},
      // COLMAP models
      {"COLMAP image with an unknown camera id",
       [](const fs::path& s) { Edit(s / "colmap_gt/images.txt", R"(\n(1( \S+){7}) 1 photo_000)", "\n$1 77 photo_000"); },
       import_colmap, {"{s}/colmap_gt/images.txt: line 5: CAMERA_ID: image 1 references unknown camera id 77"}},
      {"COLMAP camera with a negative width",
       [](const fs::path& s) { Edit(s / "colmap_gt/cameras.txt", R"(\n1 PINHOLE 128)", "\n1 PINHOLE -128"); },
       import_colmap, {"{s}/colmap_gt/cameras.txt: line 4: camera 1: width must be > 0 (got -128)"}},
      {"a photo of the model is text", [](const fs::path& s) { WriteText(s / "photos/photo_002.png", "GIF89a"); },
       import_colmap, {"{s}/photos/photo_002.png: is not a PNG file"}},
      // Agisoft projects
      {"a .psz that is not a zip", [](const fs::path& s) { WriteText(s / "scan.psz", "not a zip"); },
       "-q import-psz {s}/scan.psz {out}", {"{s}/scan.psz: not a readable zip archive"}},
      {"a .psz whose doc.xml is not XML",
       [](const fs::path& s) { WriteZip(s / "scan.psz", {{"doc.xml", "<document><chunks><chunk"}}); },
       "-q import-psz {s}/scan.psz {out}", {"{s}/scan.psz", "doc.xml"}},
      // outputs over or inside inputs (--force trusts a marker, not a name)
      {"eval --json onto the bundle's own bundle.json", none,
       "-q eval {s}/bundle --reference {s}/test --json {s}/bundle/bundle.json",
       {"{s}/bundle/bundle.json: --json is inside the bundle ({s}/bundle)"}},
      {"render into the bundle", none, "-q render {s}/bundle {s}/bundle/turntable --frames 1 --width 32 --height 24",
       {"{s}/bundle/turntable: the output is inside the bundle ({s}/bundle)"}},
      {"import-colmap into its own --images", none,
       "-q import-colmap {s}/colmap_gt {s}/photos/bundle --images {s}/photos --mesh {s}/mesh_gt.ply",
       {"{s}/photos/bundle: the output is inside --images ({s}/photos)"}},
      {"render --force over a user's folder that holds a render.json",
       [](const fs::path& s) {
         fs::create_directory(s / "mine");
         WriteText(s / "mine/render.json", "{}");
         WriteText(s / "mine/notes.txt", "precious");
       },
       "-q render {s}/bundle {s}/mine --frames 1 --width 32 --height 24 --force",
       {"{s}/mine: has no readable .ulr-output.json", "refusing to replace it even with --force"}},
      // numbers
      {"--elevation nan", none, render + " --elevation nan", {"--elevation: must be in (-90, 90) degrees"}},
      {"--depth-tolerance -1", none, render + " --depth-tolerance -1", {"--depth-tolerance: must be in [0, 0.5]"}},
      {"--border-fade 5", none, render + " --border-fade 5", {"--border-fade:"}},
      {"--gpu-memory 0.001", none, render + " --gpu-memory 0.001", {"(--gpu-memory) of 0.001 MiB cannot hold 9 views even at 16 px"}},
      {"--chunk -5", [](const fs::path& s) { WriteText(s / "scan.psz", "not a zip"); },
       "-q import-psz {s}/scan.psz {out} --chunk -5", {"--chunk: a chunk id (0 or more), or -1 for the active chunk"}},
      // a mask that does not fit its photo
      {"a reference mask of the wrong size",
       [](const fs::path& s) { ulr::WriteImage(s / "test/masks/test_000.png", ulr::Image(20, 10, 1, 1.0f)); },
       "-q eval {s}/bundle --reference {s}/test --json {out}", {"{s}/test/masks/test_000.png", "20x10"}},
  };
}

TEST(BadInput, EveryCaseIsNamedAndChangesNothing) {
  TempDir tmp;
  const fs::path good = tmp / "good";
  ASSERT_EQ(Ulr("-q synth " + good.string() + " --preset tiny --test-views 1 --noise 0").exit_code, 0);
  int number = 0;
  for (const Case& c : Catalogue()) {
    SCOPED_TRACE(c.defect);
    const fs::path root = tmp / ("case" + std::to_string(number++));
    const fs::path scene = root / "s", out = root / "out";
    fs::create_directories(root);
    fs::copy(good, scene, fs::copy_options::recursive);
    c.spoil(scene);
    const auto before = TreeUnder(root);
    const CommandResult r = Ulr(Substitute(c.command, scene, out));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    for (const std::string& expected : c.expected) {
      EXPECT_NE(r.output.find(Substitute(expected, scene, out)), std::string::npos)
          << "expected: " << Substitute(expected, scene, out) << "\n got: " << r.output;
    }
    for (const char* raw : {"terminate called", "what():", "std::", "[json.exception", "basic_filebuf", ".partial"}) {
      EXPECT_EQ(r.output.find(raw), std::string::npos) << "library text or staging path passes through: " << r.output;
    }
    EXPECT_TRUE(TreeUnder(root) == before) << "the disk changed";
    fs::remove_all(root);
  }
}

}  // namespace
