// `ulr export-web` end to end: Debian's headless Chromium loads the exported page from a
// server on 127.0.0.1 and draws the held-out cameras; each picture must match the native
// renderer's at the same camera and texture size. Also the budget and the usual rules
// for bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "io/bundle/bundle.h"
#include "io/core/error.h"
#include "io/gltf/glb.h"
#include "io/image/image.h"
#include "pipeline/eval/image_metrics.h"
#include "pipeline/eval/reference_views.h"
#include "pipeline/progress.h"
#include "pipeline/synth/synth.h"
#include "render/context/headless_context.h"
#include "render/lumigraph/lumigraph_renderer.h"
#include "tests/mask_interior.h"
#include "tests/run_ulr.h"
#include "tests/shared_scene.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace ulr {
namespace {

namespace fs = std::filesystem;
using testkit::TempDir;
using testkit::Ulr;

// The lumigraph tests' scene (made once per build).
fs::path Scene() { return testkit::DenseJugScene(); }

using testkit::ReadText;

// A capture the page posted (RGBA bytes, bottom row first) as an sRGB image, top row first.
Image ReadCapture(const fs::path& dir, int index) {
  const nlohmann::json meta = nlohmann::json::parse(ReadText(dir / ("capture_" + std::to_string(index) + ".json")));
  const int w = meta["width"], h = meta["height"];
  const std::string bytes = ReadText(dir / ("capture_" + std::to_string(index) + ".rgba"));
  EXPECT_EQ(bytes.size(), static_cast<size_t>(w) * h * 4);
  Image image(w, h, 3, 0.0f);
  for (int y = 0; y < h && bytes.size() == static_cast<size_t>(w) * h * 4; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        image.at(x, y, c) = static_cast<uint8_t>(bytes[(static_cast<size_t>(h - 1 - y) * w + x) * 4 + c]) / 255.0f;
      }
    }
  }
  return image;
}

bool HaveChromium() { return std::system("command -v chromium > /dev/null 2>&1") == 0; }

// tests/web/capture_page.py: the page at `web` in headless Chromium, what it posts into
// `captures`; true when the page finished.
bool CapturePage(const fs::path& web, const fs::path& captures, const std::string& arguments) {
  const std::string command = StrCat("python3 ", ULR_SOURCE_DIR, "/tests/web/capture_page.py --root ", web.string(),
                                     " --captures ", captures.string(), " ", arguments, " 2>&1");
  return std::system(command.c_str()) == 0;
}

TEST(WebExport, ChromiumShowsWhatUlrRenderShows) {
  ASSERT_TRUE(HaveChromium()) << "Debian's chromium is needed (config/packages.txt: run scripts/setup)";
  Progress::SetQuiet(true);
  const TempDir tmp;
  // The scene's bundle with gains far from 1 (a quarter either way, per channel): the
  // page must show them exactly as the native renderer applies them.
  const fs::path source = tmp / "bundle";
  fs::copy(Scene() / "bundle", source, fs::copy_options::recursive);
  {
    Bundle gained = ReadBundle(source);
    for (size_t v = 0; v < gained.views.size(); ++v) {
      gained.views[v].gain = v % 2 ? Eigen::Vector3d(0.8, 1.1, 1.25) : Eigen::Vector3d(1.25, 1.0, 0.8);
    }
    WriteBundleJson(gained, source);
  }
  const fs::path web = tmp / "web";
  // The views' own size, every view, high quality: the picture should be the native one.
  const testkit::CommandResult exported =
      Ulr("-q export-web " + source.string() + " " + web.string() +
          " --texture-size 160 --view-stride 1 --jpeg-quality 95");
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const nlohmann::json manifest = nlohmann::json::parse(ReadText(web / "lumigraph.json"));
  const size_t cameras = manifest["test_cameras"].size();
  ASSERT_GE(cameras, 2u);
  // The proxy is a glb other tools can read: the bundle's mesh, re-centred.
  const Bundle bundle = ReadBundle(source);
  const GlbMesh glb = ParseGlb(ReadText(web / "proxy.glb"), web / "proxy.glb");
  EXPECT_EQ(glb.mesh.faces.size(), bundle.mesh.faces.size());
  EXPECT_EQ(glb.mesh.vertices.size(), bundle.mesh.vertices.size());

  const fs::path captures = tmp / "captures";
  ASSERT_TRUE(CapturePage(web, captures, "--query 'test=1&modes=0,1,2&frames=2' --timeout 240"))
      << ReadText(captures / "chromium.log");

  // The page logged nothing and asked for nothing but the folder's own files.
  const nlohmann::json done = nlohmann::json::parse(ReadText(captures / "done.json"));
  EXPECT_TRUE(done["logged"].empty()) << done.dump(1);
  const nlohmann::json requests = nlohmann::json::parse(ReadText(captures / "requests.json"));
  size_t views_fetched = 0;
  for (const auto& r : requests) {
    const std::string path = r["path"];
    if (r["method"] == "POST") {
      EXPECT_EQ(path.rfind("/__test/", 0), 0u) << path;
      continue;
    }
    EXPECT_EQ(r["status"], 200) << path;
    const std::string file = path.substr(1, path.find('?') == std::string::npos ? std::string::npos : path.find('?') - 1);
    EXPECT_TRUE(fs::is_regular_file(web / file)) << path;
    EXPECT_EQ(file.find(".."), std::string::npos) << path;
    if (file.rfind("views/", 0) == 0) ++views_fetched;
  }
  EXPECT_GE(views_fetched, manifest["views"].size());

  // Each camera in each mode against the native renderer at the same texture size, every
  // view blended (the browser does not select views), inside the held-out masks.
  HeadlessContext context;
  LumigraphLoadOptions load;
  load.texture_size = 160;
  LumigraphRenderer native(bundle, source, load);
  const std::vector<ReferenceView> references = ReferenceViews(source, "", bundle, nullptr);
  ASSERT_EQ(references.size(), cameras);
  for (const BlendMode mode : {BlendMode::kImproved, BlendMode::kBuehler, BlendMode::kDiffuse}) {
    BlendSettings settings;
    settings.mode = mode;
    settings.selection_tile = 0;
    for (size_t i = 0; i < cameras; ++i) {
      const ReferenceView& r = references[i];
      const Image expected = EncodeSrgb(native.Render(r.camera.camera, r.camera.cam_from_local, settings));
      const Image browser = ReadCapture(captures, static_cast<int>(static_cast<size_t>(mode) * cameras + i));
      const Image full_mask = ReadImage(r.mask);
      const Image mask = testkit::Interior(full_mask);
      const ImageScores scores = ScoreImage(expected, browser, mask);
      const double with_edge = ScoreImage(expected, browser, full_mask).psnr_db;
      if (std::getenv("ULR_WEB_DEBUG")) {
        const Image heat = ErrorHeatMap(expected, browser, 0.1);
        WriteImage(StrCat(std::getenv("ULR_WEB_DEBUG"), "/m", static_cast<int>(mode), "_c", i, ".png"),
                   SideBySide({&expected, &browser, &heat}));
      }
      std::cout << "mode " << static_cast<int>(mode) << " camera " << i << ": " << scores.psnr_db << " dB over "
                << scores.mask_fraction << " of the frame (" << with_edge << " dB with the mask's edge)\n";
      EXPECT_GE(scores.psnr_db, 35.0) << "mode " << static_cast<int>(mode) << ", held-out camera " << i;
      EXPECT_GT(scores.mask_fraction, 0.05);
    }
  }
  std::cout << "headless chromium: " << done["ms_per_frame"] << " ms per frame at " << done["width"] << "x"
            << done["height"] << " (" << done["renderer"] << "), page loaded in " << done["load_ms"] << " ms\n";
}

TEST(WebExport, WithoutWebGl2ThePageSaysSoAndServeBindsTheLoopbackOnly) {
  ASSERT_TRUE(HaveChromium()) << "Debian's chromium is needed (config/packages.txt: run scripts/setup)";
  Progress::SetQuiet(true);
  const fs::path scene = Scene();
  TempDir tmp;
  const fs::path web = tmp / "web";
  // --serve after the export: Python's http.server on 127.0.0.1 (ended by the timeout).
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  const std::string serve = StrCat("timeout 60 ", ULR_EXECUTABLE, " -q export-web ", (scene / "bundle").string(), " ",
                                   web.string(), " --texture-size 64 --view-stride 8 --jpeg-quality 80 --serve --port ",
                                   port, " > ", (tmp / "serve.log").string(), " 2>&1 &");
  ASSERT_EQ(std::system(serve.c_str()), 0);
  const std::string fetch = StrCat(
      "python3 -c \"import time, urllib.request as u\nfor _ in range(300):\n  try:\n    ",
      "print(u.urlopen('http://127.0.0.1:", port, "/lumigraph.json').status); break\n  except Exception: time.sleep(0.2)\"",
      " > ", (tmp / "fetch.log").string());
  EXPECT_EQ(std::system(fetch.c_str()), 0);
  EXPECT_EQ(testkit::ReadText(tmp / "fetch.log"), "200\n") << testkit::ReadText(tmp / "serve.log");
  // The listening socket is on the loopback address (/proc/net/tcp: 0100007F), never 0.0.0.0.
  char hex_port[8];
  std::snprintf(hex_port, sizeof hex_port, "%04X", port);
  const std::string sockets = testkit::ReadText("/proc/net/tcp");
  EXPECT_NE(sockets.find(StrCat("0100007F:", hex_port, " 00000000:0000 0A")), std::string::npos) << sockets;
  EXPECT_EQ(sockets.find(StrCat("00000000:", hex_port, " 00000000:0000 0A")), std::string::npos);
  std::system(StrCat("pkill -f 'http.server ", port, "'").c_str());

  // The same page in a browser without WebGL2: a message, not a crash; nothing drawn.
  const fs::path captures = tmp / "captures";
  ASSERT_TRUE(CapturePage(web, captures, "--extra-flag=--disable-webgl --timeout 120")) << ReadText(captures / "chromium.log");
  const nlohmann::json done = nlohmann::json::parse(ReadText(captures / "done.json"));
  ASSERT_EQ(done["logged"].size(), 1u) << done.dump();
  EXPECT_NE(done["logged"][0].get<std::string>().find("no WebGL2"), std::string::npos) << done.dump();
  EXPECT_FALSE(fs::exists(captures / "capture_0.rgba"));
}

TEST(WebExport, TheBudgetHoldsAndOneTooSmallIsAnError) {
  Progress::SetQuiet(true);
  const fs::path scene = Scene();
  TempDir tmp;
  const fs::path web = tmp / "web";
  const double budget_mb = 0.6;
  const testkit::CommandResult exported =
      Ulr("export-web " + (scene / "bundle").string() + " " + web.string() + " --budget-mb 0.6 --gpu-memory 8");
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  EXPECT_NE(exported.output.find("chosen: "), std::string::npos) << exported.output;
  double folder = 0.0;
  for (const auto& e : fs::recursive_directory_iterator(web)) {
    if (e.is_regular_file()) folder += static_cast<double>(e.file_size());
  }
  EXPECT_LE(folder, budget_mb * 1e6);
  const nlohmann::json m = nlohmann::json::parse(ReadText(web / "lumigraph.json"));
  const nlohmann::json& chosen = m["export"];
  EXPECT_LE(chosen["gpu_mib"].get<double>(), 8.0);
  EXPECT_EQ(m["views"].size(), chosen["views"].get<size_t>());
  EXPECT_LE(chosen["views"].get<size_t>(), chosen["bundle_views"].get<size_t>());
  // The budget cost something, and the report says what: held-out PSNR of the choice
  // against that of the full bundle.
  EXPECT_GT(chosen["psnr_db"].get<double>(), 10.0);
  EXPECT_LE(chosen["psnr_db"].get<double>(), chosen["full_psnr_db"].get<double>() + 0.5);
  EXPECT_TRUE(chosen["view_stride"].get<int>() > 1 || chosen["texture_size"].get<int>() < 160 ||
              chosen["jpeg_quality"].get<int>() < 95)
      << chosen.dump();
  // Each view is a JPEG the size the table says; masks where the bundle has them.
  for (const auto& v : m["views"]) {
    const ImageInfo info = ReadImageInfo(web / v["image"].get<std::string>());
    EXPECT_EQ(info.width, v["content"][0].get<int>());
    EXPECT_EQ(info.height, v["content"][1].get<int>());
    EXPECT_FALSE(v["mask"].is_null());
  }

  const fs::path tiny = tmp / "tiny";
  const testkit::CommandResult refused =
      Ulr("-q export-web " + (scene / "bundle").string() + " " + tiny.string() + " --budget-mb 0.05");
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("cannot hold even the smallest export"), std::string::npos) << refused.output;
  testkit::ExpectNothingWritten(tiny);
}

TEST(WebExport, BadInputIsRefusedAndNothingIsOverwritten) {
  Progress::SetQuiet(true);
  const fs::path scene = Scene();
  TempDir tmp;
  // Not a bundle.
  fs::create_directories(tmp / "empty");
  const testkit::CommandResult not_bundle = Ulr("-q export-web " + (tmp / "empty").string() + " " + (tmp / "w").string());
  EXPECT_EQ(not_bundle.exit_code, 1);
  EXPECT_NE(not_bundle.output.find("bundle.json"), std::string::npos) << not_bundle.output;
  testkit::ExpectNothingWritten(tmp / "w");
  // Into the bundle.
  const testkit::CommandResult inside =
      Ulr("-q export-web " + (scene / "bundle").string() + " " + (scene / "bundle" / "web").string());
  EXPECT_EQ(inside.exit_code, 1);
  EXPECT_NE(inside.output.find("the bundle"), std::string::npos) << inside.output;
  EXPECT_FALSE(fs::exists(scene / "bundle" / "web"));
  // Over something that exists: refused without --force, and an unrelated folder even with it.
  fs::create_directories(tmp / "mine");
  testkit::WriteText(tmp / "mine" / "notes.txt", "keep me");
  const std::string fixed = " --texture-size 64 --view-stride 4 --jpeg-quality 80";
  const testkit::CommandResult existing =
      Ulr("-q export-web " + (scene / "bundle").string() + " " + (tmp / "mine").string() + fixed);
  EXPECT_EQ(existing.exit_code, 1);
  EXPECT_NE(existing.output.find("--force"), std::string::npos) << existing.output;
  const testkit::CommandResult forced =
      Ulr("-q export-web " + (scene / "bundle").string() + " " + (tmp / "mine").string() + fixed + " --force");
  EXPECT_EQ(forced.exit_code, 1) << forced.output;
  EXPECT_EQ(testkit::ReadText(tmp / "mine" / "notes.txt"), "keep me");
  // An earlier export is replaced with --force.
  const std::string out = (tmp / "web").string();
  ASSERT_EQ(Ulr("-q export-web " + (scene / "bundle").string() + " " + out + fixed).exit_code, 0);
  EXPECT_EQ(Ulr("-q export-web " + (scene / "bundle").string() + " " + out + fixed).exit_code, 1);
  EXPECT_EQ(Ulr("-q export-web " + (scene / "bundle").string() + " " + out + fixed + " --force").exit_code, 0);
  // Bad numbers name their option.
  const testkit::CommandResult bad_quality =
      Ulr("-q export-web " + (scene / "bundle").string() + " " + (tmp / "q").string() + " --jpeg-quality 101");
  EXPECT_EQ(bad_quality.exit_code, 1);
  EXPECT_NE(bad_quality.output.find("--jpeg-quality"), std::string::npos) << bad_quality.output;
}

}  // namespace
}  // namespace ulr
