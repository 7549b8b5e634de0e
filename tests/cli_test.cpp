// End-to-end runs of the `ulr` executable: exit codes, messages, files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <thread>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/image/image.h"
#include "tests/have_colmap.h"
#include "tests/noise_image.h"
#include "tests/run_ulr.h"
#include "tests/temp_dir.h"
#include "tests/text_files.h"

namespace {

namespace fs = std::filesystem;
using ulr::testkit::CommandResult;
using ulr::testkit::ExpectNothingWritten;
using ulr::testkit::TreeUnder;
using ulr::testkit::ReadText;
using ulr::testkit::TempDir;
using ulr::testkit::Ulr;

// Option lines of a CLI11 help page ("  --name TYPE=default   description") whose
// description is missing: neither after the option on its line nor on the next line.
std::vector<std::string> UndescribedOptions(const std::string& help) {
  std::vector<std::string> lines;
  for (size_t start = 0; start < help.size();) {
    const size_t end = help.find('\n', start);
    lines.push_back(help.substr(start, end == std::string::npos ? std::string::npos : end - start));
    start = end == std::string::npos ? help.size() : end + 1;
  }
  std::vector<std::string> undescribed;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.rfind("  -", 0) != 0) continue;
    // The option column ends at the first run of two spaces after the name.
    const size_t gap = line.find("  ", 2);
    const bool described_here = gap != std::string::npos && line.find_first_not_of(' ', gap) != std::string::npos;
    const bool described_below = i + 1 < lines.size() && lines[i + 1].rfind("      ", 0) == 0 &&
                                 lines[i + 1].find_first_not_of(' ') != std::string::npos;
    if (!described_here && !described_below) undescribed.push_back(line);
  }
  return undescribed;
}

TEST(Cli, HelpExplainsEveryCommandAndOption) {
  const CommandResult help = Ulr("--help");
  EXPECT_EQ(help.exit_code, 0);
  // Every subcommand, and options each must offer.
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"synth", {"--preset", "--object", "--mode", "--seed", "--distortion", "--noise", "--exposure-jitter",
                 "--background", "--supersampling", "--force"}},
      {"info", {"--json"}},
      {"preview", {"--frames", "--force"}},
      {"render", {"--cameras", "--mode", "--alpha", "--no-occlusion", "--texture-size", "--format", "--force"}},
      {"eval", {"--reference", "--json", "--pictures", "--poses", "--align-to", "--mode"}},
      {"view", {"--mode", "--alpha"}},
      {"import-colmap", {"--masks", "--holdout-every", "--appearance", "--force"}},
      {"reconstruct", {"--masks", "--mesh", "--workspace", "--camera-model", "--matcher", "--working-size",
                       "--max-size", "--surface", "--appearance", "--force"}},
      {"import-psz", {"--photos", "--mesh", "--chunk", "--allow-missing-photos", "--surface", "--appearance",
                      "--force"}},
      {"appearance", {"--appearance", "--appearance-tolerance", "--dry-run"}},
  };
  for (const auto& [command, options] : commands) {
    EXPECT_NE(help.output.find("  " + command + " "), std::string::npos) << command << " missing from --help";
    const CommandResult sub = Ulr(command + " --help");
    EXPECT_EQ(sub.exit_code, 0) << command;
    for (const std::string& option : options) {
      EXPECT_NE(sub.output.find(option), std::string::npos) << command << " " << option;
    }
    EXPECT_EQ(UndescribedOptions(sub.output), std::vector<std::string>{}) << command;
  }
}

TEST(Cli, UsageErrorsExitNonZero) {
  EXPECT_EQ(Ulr("").exit_code, 106);  // CLI11: a subcommand is required
  EXPECT_NE(Ulr("synth").exit_code, 0);
  const CommandResult bad = Ulr("synth /tmp/never --preset huge");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("unknown capture preset 'huge'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists("/tmp/never"));
  // Named choices are parsed as the command line is read, by the library's own parsers.
  const CommandResult mode = Ulr("render /tmp/never /tmp/never-out --mode fancy");
  EXPECT_NE(mode.exit_code, 0);
  EXPECT_NE(mode.output.find("--mode: unknown blending mode 'fancy' (improved, buehler, diffuse)"), std::string::npos)
      << mode.output;
  const CommandResult masks = Ulr("import-psz /tmp/never.psz /tmp/never --estimate-masks sometimes");
  EXPECT_NE(masks.exit_code, 0);
  EXPECT_NE(masks.output.find("--estimate-masks: 'sometimes' (choose auto, always or never)"), std::string::npos)
      << masks.output;
  EXPECT_FALSE(fs::exists("/tmp/never-out"));
}

TEST(Cli, SynthInfoPreviewChainHeadless) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  const CommandResult synth = Ulr("synth " + scene + " --preset tiny --test-views 1");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  EXPECT_NE(synth.output.find("EGL"), std::string::npos);
  EXPECT_NE(synth.output.find("synth: photos: 9/9"), std::string::npos) << synth.output;

  const CommandResult info = Ulr("info " + scene + "/bundle");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("9 in the blend set, 1 held out"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("2048 px"), std::string::npos);

  // The ground-truth bundle against the ground-truth COLMAP model of the same photos:
  // the same cameras (re-centred), so no error; the held-out test view is not in it.
  const CommandResult poses = Ulr("eval " + scene + "/bundle --poses " + scene + "/colmap_gt");
  ASSERT_EQ(poses.exit_code, 0) << poses.output;
  EXPECT_NE(poses.output.find("9 cameras compared"), std::string::npos) << poses.output;
  EXPECT_NE(poses.output.find("scale 1"), std::string::npos) << poses.output;
  EXPECT_NE(poses.output.find("rotation: median 0"), std::string::npos) << poses.output;
  EXPECT_EQ(poses.output.find("proxy:"), std::string::npos) << "a COLMAP model has no mesh to compare";
  // Against a bundle its proxy is compared too: the bundle with itself, no distance.
  const CommandResult itself = Ulr("eval " + scene + "/bundle --poses " + scene + "/bundle");
  ASSERT_EQ(itself.exit_code, 0) << itself.output;
  EXPECT_NE(itself.output.find("proxy:    chamfer 0.000% of the scene radius"), std::string::npos) << itself.output;
  // ... and seen from its held-out view, no pixel of the mask has its depth wrong.
  EXPECT_NE(itself.output.find("on at most 0.00% of a view's mask"), std::string::npos) << itself.output;
  // At the test views, in the reference's frame, with the JSON beside it.
  const std::string json = (tmp / "geometry.json").string();
  const CommandResult at_tests =
      Ulr("eval " + scene + "/bundle --poses " + scene + "/bundle --reference " + scene + "/test --json " + json);
  ASSERT_EQ(at_tests.exit_code, 0) << at_tests.output;
  const nlohmann::json geometry = nlohmann::json::parse(ReadText(json));
  ASSERT_EQ(geometry["depth"]["views"].size(), 1u) << geometry.dump();
  EXPECT_GT(geometry["depth"]["views"][0]["scored_pixels"].get<int>(), 100);
  EXPECT_EQ(geometry["depth"]["views"][0]["depth_wrong_share"].get<double>(), 0.0);
  EXPECT_LT(geometry["proxy_chamfer_share"].get<double>(), 1e-9);
  // An existing report is replaced only with --force.
  EXPECT_EQ(Ulr("eval " + scene + "/bundle --poses " + scene + "/bundle --json " + json).exit_code, 1);
  EXPECT_EQ(Ulr("-q eval " + scene + "/bundle --poses " + scene + "/bundle --json " + json + " --force").exit_code, 0);

  const CommandResult info_json = Ulr("info --json " + scene + "/bundle");
  EXPECT_EQ(info_json.exit_code, 0);
  EXPECT_NE(info_json.output.find("\"gpu_memory\""), std::string::npos);

  const std::string frames = (tmp / "frames").string();
  const CommandResult preview = Ulr("-q preview " + scene + "/bundle " + frames + " --frames 3 --width 64 --height 48");
  ASSERT_EQ(preview.exit_code, 0) << preview.output;
  EXPECT_TRUE(fs::exists(tmp / "frames/frame_002.png"));
  EXPECT_TRUE(fs::exists(tmp / "frames/preview.json"));
}

TEST(Cli, NeverOverwritesWithoutForce) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0").exit_code, 0);
  const auto before = fs::last_write_time(tmp / "scene/scene.json");
  const CommandResult again = Ulr("-q synth " + scene + " --preset tiny --test-views 0");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("already exists; pass --force"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(tmp / "scene/scene.json"), before);
  EXPECT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0 --force").exit_code, 0);

  // --force is not a licence to delete a folder that ulr did not write.
  fs::create_directories(tmp / "holiday");
  std::ofstream(tmp / "holiday/IMG_0001.JPG") << "precious";
  const CommandResult foreign = Ulr("-q synth " + (tmp / "holiday").string() + " --preset tiny --force");
  EXPECT_EQ(foreign.exit_code, 1);
  EXPECT_TRUE(fs::exists(tmp / "holiday/IMG_0001.JPG"));
}

TEST(Cli, InfoRejectsABrokenBundleNamingFileAndField) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0").exit_code, 0);
  fs::remove(tmp / "scene/bundle/images/photo_004.png");
  const CommandResult info = Ulr("info " + scene + "/bundle");
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.output.find("bundle.json: views[4].image: missing file"), std::string::npos)
      << info.output;
  const CommandResult none = Ulr("info " + (tmp / "nothing").string());
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.output.find("nothing"), std::string::npos);
}

}  // namespace

namespace {

// A camera path through a bundle's held-out views, written by hand as a user's
// recorded file would be.
void WritePathFromHeldout(const fs::path& bundle_json, const fs::path& path) {
  const std::string text = ReadText(bundle_json);
  const size_t start = text.find("\"heldout_views\"");
  ASSERT_NE(start, std::string::npos);
  const size_t open = text.find('[', start);
  int depth = 0;
  size_t close = open;
  for (; close < text.size(); ++close) {
    if (text[close] == '[') ++depth;
    if (text[close] == ']' && --depth == 0) break;
  }
  std::ofstream(path) << "{\"format\": \"ulr-camera-path\", \"version\": 1, \"frames\": "
                      << text.substr(open, close - open + 1) << "}\n";
}

// `ulr bench` on the tiny preset: its table, JSON and plot, the Pareto front among
// them, and a budget's pick as a command line that `ulr render` accepts.
TEST(Cli, BenchWritesItsTableJsonAndPlot) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 2 --noise 0").exit_code, 0);
  const std::string json = (tmp / "bench.json").string(), plot = (tmp / "bench.svg").string();
  const CommandResult bench = Ulr("-q bench " + scene + "/bundle --json " + json + " --plot " + plot +
                                  " --repeats 1 --budgets 0 0.05 --view-strides 2 --budget-ms 100000");
  ASSERT_EQ(bench.exit_code, 0) << bench.output;
  EXPECT_NE(bench.output.find("ms/frame"), std::string::npos) << bench.output;
  EXPECT_NE(bench.output.find("every view (no selection)"), std::string::npos) << bench.output;
  const nlohmann::json report = nlohmann::json::parse(ReadText(tmp / "bench.json"));
  // base, every view, budgets 0 and 0.05, two modes, two texture and two output sizes, one stride.
  ASSERT_EQ(report["results"].size(), 11u) << report.dump(2);
  int front = 0;
  for (const auto& r : report["results"]) {
    EXPECT_GT(r["ms_per_frame"].get<double>(), 0.0);
    EXPECT_GT(r["psnr_db"].get<double>(), 10.0);
    // synth's test views are at the photos' exposure: matching it can cost no more than
    // scoring half the pixels does
    EXPECT_GT(r["psnr_matched_db"].get<double>(), r["psnr_db"].get<double>() - 1.0);
    EXPECT_GT(r["gpu_mib"].get<double>(), 0.0);
    front += r["pareto"].get<bool>() ? 1 : 0;
  }
  EXPECT_GE(front, 1);
  const std::string svg = ReadText(tmp / "bench.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  size_t circles = 0;
  for (size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 11u);
  EXPECT_NE(svg.find("class=\"pareto\""), std::string::npos);
  // The pick within the budget is a command line `ulr render` runs.
  const std::string command = report["picked_command"].get<std::string>();
  const size_t out = command.find(" OUT ");
  ASSERT_NE(out, std::string::npos) << command;
  const std::string args = command.substr(out + 5);
  const CommandResult render = Ulr("-q render " + scene + "/bundle " + (tmp / "picked").string() + " " + args);
  EXPECT_EQ(render.exit_code, 0) << render.output;
  // An existing report is kept without --force; a budget nothing meets is an error.
  const CommandResult again = Ulr("-q bench " + scene + "/bundle --json " + json + " --repeats 1");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  const CommandResult tight = Ulr("-q bench " + scene + "/bundle --repeats 1 --modes 0 --texture-scales 1 "
                                  "--output-scales 1 --view-strides 1 --budgets 0 --budget-mb 0.0001");
  EXPECT_EQ(tight.exit_code, 1);
  EXPECT_NE(tight.output.find("no setting fits"), std::string::npos) << tight.output;
}

// Nine photos are too few to fit gains: auto says why and leaves the bundle as it was, a
// model asked for by name is an error naming the reason, and nothing is written either way;
// a missing bundle and an unknown model are errors too.
TEST(Cli, AppearanceOnTooFewPhotosChangesNothingAndSaysWhy) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 2 --exposure-jitter 0.3").exit_code, 0);
  const std::string before = ReadText(scene + "/bundle/bundle.json");
  const CommandResult automatic = Ulr("-q appearance " + scene + "/bundle");
  ASSERT_EQ(automatic.exit_code, 0) << automatic.output;
  EXPECT_NE(automatic.output.find("none (auto: "), std::string::npos) << automatic.output;
  EXPECT_NE(automatic.output.find("left unchanged"), std::string::npos) << automatic.output;
  const CommandResult named = Ulr("-q appearance " + scene + "/bundle --appearance exposure");
  EXPECT_EQ(named.exit_code, 1) << named.output;
  EXPECT_NE(named.output.find("pairs of photos"), std::string::npos) << named.output;
  EXPECT_EQ(ReadText(scene + "/bundle/bundle.json"), before);
  const CommandResult missing = Ulr("-q appearance " + (tmp / "nothing").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find((tmp / "nothing").string()), std::string::npos) << missing.output;
  EXPECT_NE(Ulr("-q appearance " + scene + "/bundle --appearance vignetting").exit_code, 0);
}

TEST(Cli, RenderAndEvalHeadless) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 2 --noise 0").exit_code, 0);
  const CommandResult render = Ulr("-q render " + scene + "/bundle " + (tmp / "frames").string() +
                                   " --cameras orbit --frames 2 --width 64 --height 48");
  ASSERT_EQ(render.exit_code, 0) << render.output;
  EXPECT_NE(render.output.find("ms per frame"), std::string::npos);
  EXPECT_TRUE(fs::exists(tmp / "frames/frame_001.png"));
  EXPECT_TRUE(fs::exists(tmp / "frames/render.json"));
  const CommandResult exr = Ulr("-q render " + scene + "/bundle " + (tmp / "exr").string() +
                                " --cameras heldout --format exr --mode buehler --k 3");
  ASSERT_EQ(exr.exit_code, 0) << exr.output;
  EXPECT_TRUE(fs::exists(tmp / "exr/test_000.exr"));

  const CommandResult eval = Ulr("-q eval " + scene + "/bundle --reference " + scene + "/test --json " +
                                 (tmp / "scores.json").string() + " --pictures " + (tmp / "pictures").string());
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  EXPECT_NE(eval.output.find("mean  PSNR"), std::string::npos) << eval.output;
  EXPECT_NE(ReadText(tmp / "scores.json").find("\"mean_ssim\""), std::string::npos);
  EXPECT_TRUE(fs::exists(tmp / "pictures/test_001.png"));
  // Without --reference: the bundle's own held-out views.
  EXPECT_EQ(Ulr("-q eval " + scene + "/bundle").exit_code, 0);
  // Aligned to the bundle itself, the reference views stay where they are.
  const CommandResult aligned =
      Ulr("-q eval " + scene + "/bundle --reference " + scene + "/test --align-to " + scene + "/bundle");
  ASSERT_EQ(aligned.exit_code, 0) << aligned.output;
  const auto mean_psnr = [](const std::string& output) {
    const size_t at = output.find("mean  PSNR ");
    return at == std::string::npos ? -1.0 : std::stod(output.substr(at + 11));
  };
  EXPECT_NE(aligned.output.find("reference aligned through"), std::string::npos) << aligned.output;
  EXPECT_NEAR(mean_psnr(aligned.output), mean_psnr(eval.output), 0.011) << aligned.output;
  const CommandResult unreferenced = Ulr("-q eval " + scene + "/bundle --align-to " + scene + "/bundle");
  EXPECT_EQ(unreferenced.exit_code, 1);
  EXPECT_NE(unreferenced.output.find("--align-to needs --reference"), std::string::npos) << unreferenced.output;

  const CommandResult bad = Ulr("-q render " + scene + "/bundle " + (tmp / "bad").string() + " --alpha 0.5");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("--alpha"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp / "bad"));
  // The photos' own cameras are pinhole here, so they can be rendered from...
  EXPECT_EQ(Ulr("-q render " + scene + "/bundle " + (tmp / "gt").string() + " --cameras " + scene +
                "/colmap_gt").exit_code, 0);
  // ...but distorted cameras must be undistorted first.
  const std::string lens = (tmp / "lens").string();
  ASSERT_EQ(Ulr("-q synth " + lens + " --preset tiny --test-views 0 --distortion radial").exit_code, 0);
  const CommandResult distorted = Ulr("-q render " + lens + "/bundle " + (tmp / "d").string() +
                                      " --cameras " + lens + "/colmap_gt");
  EXPECT_EQ(distorted.exit_code, 1);
  EXPECT_NE(distorted.output.find("must be undistorted"), std::string::npos) << distorted.output;
  EXPECT_FALSE(fs::exists(tmp / "d"));
}

// eval's outputs follow the same rules: an existing --json is replaced only with --force
// and only when it is an earlier report, and nothing is written inside an input.
TEST(Cli, EvalNeverOverwritesWhatItDidNotWrite) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 1 --noise 0").exit_code, 0);
  const std::string eval = "-q eval " + scene + "/bundle --reference " + scene + "/test";
  std::ofstream(tmp / "notes.json") << "{\"mine\": true}\n";
  const CommandResult refused = Ulr(eval + " --json " + (tmp / "notes.json").string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("notes.json: already exists; pass --force"), std::string::npos) << refused.output;
  const CommandResult forced = Ulr(eval + " --json " + (tmp / "notes.json").string() + " --force");
  EXPECT_EQ(forced.exit_code, 1);
  EXPECT_NE(forced.output.find("is not an earlier `ulr eval` report"), std::string::npos) << forced.output;
  EXPECT_EQ(ReadText(tmp / "notes.json"), "{\"mine\": true}\n");
  // An earlier report is replaced with --force, and only then.
  ASSERT_EQ(Ulr(eval + " --json " + (tmp / "scores.json").string()).exit_code, 0);
  EXPECT_EQ(Ulr(eval + " --json " + (tmp / "scores.json").string()).exit_code, 1);
  EXPECT_EQ(Ulr(eval + " --json " + (tmp / "scores.json").string() + " --force").exit_code, 0);
  EXPECT_NE(ReadText(tmp / "scores.json").find("\"mean_psnr_db\""), std::string::npos);
  // Never inside an input, --force or not: the bundle stays readable.
  const std::string bundle_json = ReadText(tmp / "scene/bundle/bundle.json");
  const CommandResult inside = Ulr(eval + " --json " + scene + "/bundle/bundle.json --force");
  EXPECT_EQ(inside.exit_code, 1);
  EXPECT_NE(inside.output.find("--json is inside the bundle"), std::string::npos) << inside.output;
  EXPECT_EQ(ReadText(tmp / "scene/bundle/bundle.json"), bundle_json);
  const CommandResult pictures = Ulr(eval + " --pictures " + scene + "/test/pictures");
  EXPECT_EQ(pictures.exit_code, 1);
  EXPECT_NE(pictures.output.find("--pictures is inside the reference views"), std::string::npos) << pictures.output;
  EXPECT_FALSE(fs::exists(tmp / "scene/test/pictures"));
  EXPECT_EQ(Ulr("info " + scene + "/bundle").exit_code, 0);
}

// An import never writes into its inputs, nor replaces a bundle that holds one of them
// (--images pointing into the bundle it would replace).
TEST(Cli, ImportsNeverWriteIntoOrReplaceTheirInputs) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0 --noise 0").exit_code, 0);
  const std::string model = scene + "/colmap_gt --mesh " + scene + "/mesh_gt.ply";
  const std::string bundle = (tmp / "b").string();
  ASSERT_EQ(Ulr("-q import-colmap " + model + " --images " + scene + "/photos " + bundle).exit_code, 0);
  const size_t images = static_cast<size_t>(std::distance(fs::directory_iterator(tmp / "b/images"), {}));
  const CommandResult own = Ulr("-q import-colmap " + model + " --images " + bundle + "/images " + bundle + " --force");
  EXPECT_EQ(own.exit_code, 1);
  EXPECT_NE(own.output.find("--images is inside the output"), std::string::npos) << own.output;
  EXPECT_EQ(static_cast<size_t>(std::distance(fs::directory_iterator(tmp / "b/images"), {})), images);
  const CommandResult inside = Ulr("-q import-colmap " + model + " --images " + scene + "/photos " + scene + "/photos/b");
  EXPECT_EQ(inside.exit_code, 1);
  EXPECT_NE(inside.output.find("the output is inside --images"), std::string::npos) << inside.output;
  EXPECT_FALSE(fs::exists(tmp / "scene/photos/b"));
}

// A reference mask of the wrong size is named with both sizes, not as a library's text.
TEST(Cli, EvalNamesAMaskOfTheWrongSize) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 1 --noise 0").exit_code, 0);
  const fs::path mask = tmp / "scene/test/masks/test_000.png";
  ASSERT_TRUE(fs::exists(mask));
  const ulr::ImageInfo image = ulr::ReadImageInfo(tmp / "scene/test/images/test_000.png");
  ulr::WriteImage(mask, ulr::Image(image.width / 2, image.height / 2, 1, 1.0f));
  const CommandResult r = Ulr("-q eval " + scene + "/bundle --reference " + scene + "/test");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(mask.string() + ": is " + std::to_string(image.width / 2) + "x" +
                          std::to_string(image.height / 2) + " but its image"),
            std::string::npos) << r.output;
  // The depth check reads the same masks: named there too.
  const CommandResult depth = Ulr("-q eval " + scene + "/bundle --poses " + scene + "/bundle --reference " + scene + "/test");
  EXPECT_EQ(depth.exit_code, 1);
  EXPECT_NE(depth.output.find(mask.string() + ": is " + std::to_string(image.width / 2) + "x"), std::string::npos)
      << depth.output;
}

// Numbers out of range, NaN and infinity are refused before anything renders, naming
// the option; no output appears.
TEST(Cli, BadNumbersAreRefusedNamingTheOption) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 1 --noise 0").exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--elevation nan", "--elevation"},     {"--elevation inf", "--elevation"},
      {"--elevation 95", "--elevation"},      {"--depth-tolerance -1", "--depth-tolerance"},
      {"--depth-tolerance nan", "--depth-tolerance"}, {"--border-fade 5", "--border-fade"},
      {"--gpu-memory 0.001", "--gpu-memory"}, {"--gpu-memory inf", "--gpu-memory"},
      {"--alpha nan", "--alpha"}};
  for (const auto& [option, named] : cases) {
    const fs::path out = tmp / "frames";
    const CommandResult render = Ulr("-q render " + scene + "/bundle " + out.string() + " --frames 1 " + option);
    EXPECT_EQ(render.exit_code, 1) << option << ": " << render.output;
    EXPECT_NE(render.output.find(named), std::string::npos) << option << ": " << render.output;
    EXPECT_FALSE(fs::exists(out)) << option;
  }
  const CommandResult eval = Ulr("-q eval " + scene + "/bundle --reference " + scene + "/test --border-fade -0.1");
  EXPECT_EQ(eval.exit_code, 1) << eval.output;
  EXPECT_NE(eval.output.find("--border-fade"), std::string::npos) << eval.output;
}

TEST(Cli, ViewerScreenshotMatchesTheHeadlessRender) {
  if (std::system("command -v xvfb-run > /dev/null") != 0) {
    GTEST_SKIP() << "xvfb-run not installed (package xvfb)";
  }
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 2 --noise 0").exit_code, 0);
  WritePathFromHeldout(tmp / "scene/bundle/bundle.json", tmp / "path.json");
  const std::string view = "xvfb-run -a -s '-screen 0 640x480x24' " + std::string(ULR_EXECUTABLE) +
                           " view " + scene + "/bundle --play " + (tmp / "path.json").string() +
                           " --screenshot " + (tmp / "shot.png").string() + " --exit > /dev/null 2>&1";
  ASSERT_EQ(std::system(view.c_str()), 0);
  ASSERT_EQ(Ulr("-q render " + scene + "/bundle " + (tmp / "frames").string() + " --cameras " +
                (tmp / "path.json").string()).exit_code, 0);
  // The last frame of the path, in the window, equals the headless render of it
  // (oiiotool: every channel of every pixel within 1/255).
  const std::string diff = "oiiotool " + (tmp / "shot.png").string() + " " +
                           (tmp / "frames/test_001.png").string() + " --diff --fail 0.004 > /dev/null";
  EXPECT_EQ(std::system(diff.c_str()), 0) << "the viewer's screenshot differs from `ulr render`";
  // While the camera moves the viewer draws smaller to hold its target: a renderer this
  // slow (a target of 1000 fps) is held at the smallest size it may draw.
  const std::string orbit = "xvfb-run -a -s '-screen 0 640x480x24' " + std::string(ULR_EXECUTABLE) + " view " + scene +
                            "/bundle --width 320 --height 240 --orbit-frames 6 --target-fps 1000 > " +
                            (tmp / "orbit.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(orbit.c_str()), 0) << ReadText(tmp / "orbit.txt");
  EXPECT_NE(ReadText(tmp / "orbit.txt").find("fps while moving, drawn at 0.125 of its width and height"), std::string::npos)
      << ReadText(tmp / "orbit.txt");
}

}  // namespace

namespace {

void WriteNoisePhotos(const fs::path& folder, int count, int width, int height) {
  fs::create_directories(folder);
  for (int i = 0; i < count; ++i) {
    ulr::WriteImage(folder / ("noise_" + std::to_string(i) + ".png"),
                    ulr::testkit::NoiseImage(width, height, static_cast<uint32_t>(7 + i)));
  }
}

}  // namespace

TEST(Cli, ReconstructRefusesBadPhotoFolders) {
  TempDir tmp;
  fs::create_directories(tmp / "empty");
  CommandResult r = Ulr("reconstruct " + (tmp / "empty").string() + " " + (tmp / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no photos here"), std::string::npos) << r.output;
  ExpectNothingWritten(tmp / "out");

  r = Ulr("reconstruct " + (tmp / "missing").string() + " " + (tmp / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not a folder of photos"), std::string::npos) << r.output;

  WriteNoisePhotos(tmp / "two", 2, 64, 48);
  r = Ulr("reconstruct " + (tmp / "two").string() + " " + (tmp / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("found 2 usable photos"), std::string::npos) << r.output;
  ExpectNothingWritten(tmp / "out");
  EXPECT_FALSE(fs::exists(tmp / "out.workspace"));
}

// A full disk at any point: the command either succeeds with every file whole (each
// image decodes, each report parses) or fails naming the file, with no output and no
// staging folder left. RLIMIT_FSIZE (ulimit -f, SIGXFSZ ignored) at several sizes.
TEST(Cli, AFullDiskNeverLeavesAPartialOutput) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 1 --noise 0").exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"render", "-q render " + scene + "/bundle OUT --frames 3 --width 64 --height 48"},
      {"preview", "-q preview " + scene + "/bundle OUT --frames 3 --width 64 --height 48"},
      {"eval", "-q eval " + scene + "/bundle --reference " + scene + "/test --pictures OUT"},
      {"synth", "-q synth OUT --preset tiny --test-views 1"}};
  const auto StrCatSpace = [](int kib, const char* outcome) { return " " + std::to_string(kib) + " " + outcome; };
  for (const auto& [name, command] : commands) {
    std::string outcomes;
    for (const int kib : {1, 4, 16, 64, 4096}) {
      const fs::path out = tmp / (name + "-" + std::to_string(kib));
      std::string args = command;
      args.replace(args.find("OUT"), 3, out.string());
      const CommandResult r = Ulr(args, "", "trap '' XFSZ; ulimit -f " + std::to_string(kib) + "; ");
      if (r.exit_code == 0) {
        for (const auto& entry : fs::recursive_directory_iterator(out)) {
          const fs::path p = entry.path();
          if (p.extension() == ".png") {
            EXPECT_NO_THROW(ulr::CheckImageDecodes(p)) << p;
          } else if (p.extension() == ".json") {
            EXPECT_NE(ReadText(p).find('}'), std::string::npos) << p;
          }
        }
      } else {
        EXPECT_EQ(r.exit_code, 1) << name << " at " << kib << " KiB: " << r.output;
        EXPECT_NE(r.output.find("File too large"), std::string::npos) << name << " at " << kib << " KiB: " << r.output;
        EXPECT_EQ(r.output.find(".partial"), std::string::npos) << "names the staging path: " << r.output;
        ExpectNothingWritten(out);
      }
      outcomes += StrCatSpace(kib, r.exit_code == 0 ? "ok" : "refused");
      if (kib == 4096) {
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
      } else if (kib == 1) {
        EXPECT_EQ(r.exit_code, 1) << name << " wrote less than a KiB?";
      }
    }
    std::cout << name << " under a file-size limit (KiB):" << outcomes << "\n";
  }
}

// A small tmpfs, mounted for the object's lifetime: a disk that really fills (ENOSPC,
// for every process and the staging folder too), not a per-process file-size limit.
// Needs root (or CAP_SYS_ADMIN); Mounted() says whether it worked.
class SmallTmpfs {
 public:
  SmallTmpfs(const fs::path& at, size_t bytes) : at_(at) {
    fs::create_directories(at);
    mounted_ = ::geteuid() == 0 &&
               ::mount("tmpfs", at.c_str(), "tmpfs", 0, ("size=" + std::to_string(bytes)).c_str()) == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(at_.c_str(), MNT_DETACH);
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  bool Mounted() const { return mounted_; }
  // Writes a file that leaves `bytes` free (to the filesystem's block).
  void FillLeaving(const fs::path& filler, size_t bytes) const {
    struct statvfs info {};
    ::statvfs(at_.c_str(), &info);
    const size_t free_bytes = static_cast<size_t>(info.f_bavail) * info.f_frsize;
    std::ofstream out(filler, std::ios::binary);
    const std::string block(4096, 'x');
    for (size_t written = 0; written + bytes + block.size() <= free_bytes; written += block.size()) out << block;
  }

 private:
  fs::path at_;
  bool mounted_ = false;
};

// A disk that fills up: a new output is refused whole (nothing left, no staging folder);
// a --force replacement that does not fit fails and leaves the earlier output exactly
// as it was. Only where a tmpfs can be mounted (root); the file-size limit above
// covers the rest without root.
TEST(Cli, AFullTmpfsKeepsTheEarlierOutputAndLeavesNoPartialOne) {
  TempDir tmp;
  SmallTmpfs disk(tmp / "disk", 16 << 20);
  if (!disk.Mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): the file-size-limit test stands in";
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 1 --noise 0").exit_code, 0);
  // Each command twice: a first output, then a different one over it with --force.
  struct Command {
    std::string name, first, second;
  };
  const std::vector<Command> commands = {
      {"render", "-q render " + scene + "/bundle OUT --frames 2 --width 64 --height 48",
       "-q render " + scene + "/bundle OUT --frames 3 --width 96 --height 72 --force"},
      {"eval", "-q eval " + scene + "/bundle --reference " + scene + "/test --pictures OUT",
       "-q eval " + scene + "/bundle --reference " + scene + "/test --pictures OUT --mode diffuse --force"},
      {"synth", "-q synth OUT --preset tiny --test-views 1", "-q synth OUT --preset tiny --test-views 2 --force"}};
  const auto with_output = [](std::string args, const fs::path& out) {
    return args.replace(args.find("OUT"), 3, out.string());
  };
  for (const Command& c : commands) {
    const fs::path out = tmp / "disk" / c.name;
    ASSERT_EQ(Ulr(with_output(c.first, out)).exit_code, 0) << c.name;
    const std::map<fs::path, std::string> before = TreeUnder(out);
    // What the replacement needs, written elsewhere: the disk is left a share of it.
    const fs::path probe = tmp / (c.name + "-probe");
    ASSERT_EQ(Ulr(with_output(c.second, probe)).exit_code, 0) << c.name;
    size_t needed = 0;
    for (const auto& entry : fs::recursive_directory_iterator(probe)) {
      if (entry.is_regular_file()) needed += static_cast<size_t>(entry.file_size());
    }
    for (const double share : {0.0, 0.5}) {  // nothing free, and half of what it needs
      const fs::path filler = tmp / "disk" / "filler";
      const size_t free_bytes = static_cast<size_t>(share * static_cast<double>(needed));
      disk.FillLeaving(filler, free_bytes);
      const std::string where = c.name + " with " + std::to_string(free_bytes) + " of " + std::to_string(needed) +
                                " bytes free";
      const CommandResult replaced = Ulr(with_output(c.second, out));
      EXPECT_EQ(replaced.exit_code, 1) << where << ": " << replaced.output;
      EXPECT_NE(replaced.output.find("No space left on device"), std::string::npos) << where << ": " << replaced.output;
      EXPECT_EQ(replaced.output.find(".partial"), std::string::npos) << "names the staging path: " << replaced.output;
      EXPECT_TRUE(TreeUnder(out) == before) << where << ": the earlier output changed";
      const fs::path fresh = tmp / "disk" / (c.name + "-new");
      const CommandResult refused = Ulr(with_output(c.first, fresh));
      EXPECT_EQ(refused.exit_code, 1) << where << ": " << refused.output;
      ExpectNothingWritten(fresh);
      fs::remove(filler);
    }
    fs::remove_all(out);
    EXPECT_TRUE(fs::is_empty(tmp / "disk")) << c.name << " left something behind";
  }
}

TEST(Cli, ReconstructNeedsAWorkingColmap) {
  TempDir tmp;
  WriteNoisePhotos(tmp / "photos", 3, 64, 48);
  const std::string args = "reconstruct " + (tmp / "photos").string() + " " + (tmp / "out").string();
  CommandResult r = Ulr(args, "ULR_COLMAP=" + (tmp / "no-such-colmap").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("ULR_COLMAP=" + (tmp / "no-such-colmap").string() + ": no such file"), std::string::npos)
      << r.output;
  // A COLMAP older than the options ulr uses.
  const fs::path old = tmp / "colmap-3.6";
  std::ofstream(old) << "#!/bin/sh\necho 'COLMAP 3.6 -- Structure-from-Motion and Multi-View Stereo'\n"
                        "echo '(Commit Unknown on Unknown without CUDA)'\n";
  fs::permissions(old, fs::perms::owner_all);
  r = Ulr(args, "ULR_COLMAP=" + old.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("COLMAP 3.6; ulr needs 3.8"), std::string::npos) << r.output;
  // Something else on that path.
  std::ofstream(old) << "#!/bin/sh\necho 'hello'\n";
  r = Ulr(args, "ULR_COLMAP=" + old.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("does not look like COLMAP"), std::string::npos) << r.output;
  ExpectNothingWritten(tmp / "out");
}

TEST(Cli, ReconstructNeverReplacesABundleWithoutForce) {
  if (!ulr::testkit::HaveColmap()) GTEST_SKIP() << "colmap is not installed";
  TempDir tmp;
  WriteNoisePhotos(tmp / "photos", 3, 64, 48);
  fs::create_directories(tmp / "out");
  std::ofstream(tmp / "out/keep.txt") << "precious";
  const CommandResult r = Ulr("reconstruct " + (tmp / "photos").string() + " " + (tmp / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("exists"), std::string::npos) << r.output;
  std::ifstream in(tmp / "out/keep.txt");
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "precious");
}

TEST(Cli, ReconstructSaysWhichPhotosFailedToRegister) {
  if (!ulr::testkit::HaveColmap()) GTEST_SKIP() << "colmap is not installed";
  TempDir tmp;
  // Unrelated photos: features everywhere, but no two photos show the same scene.
  WriteNoisePhotos(tmp / "photos", 5, 96, 72);
  // Every matching route gets as far as the mapper, whose failure is explained.
  for (const std::string matcher : {"auto", "plan", "vocab-tree"}) {
    const CommandResult r = Ulr("reconstruct " + (tmp / "photos").string() + " " + (tmp / "out").string() +
                                " --matcher " + matcher + " --workspace " + (tmp / ("ws-" + matcher)).string());
    EXPECT_EQ(r.exit_code, 1) << matcher;
    EXPECT_TRUE(r.output.find("registered none of the 5 photos") != std::string::npos ||
                r.output.find("registered only") != std::string::npos) << matcher << ":\n" << r.output;
    EXPECT_NE(r.output.find("try"), std::string::npos) << r.output;
    ExpectNothingWritten(tmp / "out");
  }
}

// `ulr ARGS` started in the background (output to `log`), for a signal to reach it.
pid_t StartUlr(const std::string& args, const std::string& env, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string command = "exec env -u DISPLAY " + env + " " + std::string(ULR_EXECUTABLE) + " " + args +
                                " > " + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Waits up to `seconds` for `pid` to end; its exit code, or -1 if it did not end.
int WaitFor(pid_t pid, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

// SIGTERM stops a reconstruct cleanly: the COLMAP it waits for (a stand-in that hangs)
// ends with it, no bundle or staging folder is left, and the exit code says so.
TEST(Cli, SigtermEndsReconstructAndTheColmapItRuns) {
  TempDir tmp;
  WriteNoisePhotos(tmp / "photos", 3, 64, 48);
  const fs::path colmap = tmp / "colmap", child = tmp / "child.pid";
  std::ofstream(colmap) << "#!/bin/sh\nif [ \"$1\" = -h ]; then\n"
                           "  echo 'COLMAP 3.8 -- Structure-from-Motion and Multi-View Stereo'\n"
                           "  echo '(Commit Unknown on Unknown without CUDA)'; exit 0\nfi\n"
                           "echo $$ > " << child.string() << ".tmp && mv " << child.string() << ".tmp " << child.string()
                        << "\nexec sleep 120\n";
  fs::permissions(colmap, fs::perms::owner_all);
  const pid_t ulr = StartUlr("reconstruct " + (tmp / "photos").string() + " " + (tmp / "out").string() +
                                 " --workspace " + (tmp / "ws").string(),
                             "ULR_COLMAP=" + colmap.string(), tmp / "log");
  for (int i = 0; i < 400 && !fs::exists(child); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(child)) << "the stand-in colmap never ran: " << ReadText(tmp / "log");
  std::ifstream in(child);
  pid_t colmap_pid = 0;
  in >> colmap_pid;
  ASSERT_GT(colmap_pid, 0);
  ::kill(ulr, SIGTERM);
  EXPECT_EQ(WaitFor(ulr, 20), 128 + SIGTERM) << ReadText(tmp / "log");
  EXPECT_NE(ReadText(tmp / "log").find("interrupted by SIGTERM"), std::string::npos) << ReadText(tmp / "log");
  EXPECT_NE(::kill(colmap_pid, 0), 0) << "colmap outlived ulr";
  ExpectNothingWritten(tmp / "out");
}

// SIGTERM during a render: no frames folder and no staging folder are left.
TEST(Cli, SigtermDuringARenderLeavesNoPartialOutput) {
  TempDir tmp;
  const std::string scene = (tmp / "scene").string();
  ASSERT_EQ(Ulr("-q synth " + scene + " --preset tiny --test-views 0").exit_code, 0);
  const pid_t ulr = StartUlr("-q render " + scene + "/bundle " + (tmp / "frames").string() +
                                 " --frames 3600 --width 320 --height 240",
                             "", tmp / "log");
  // Until it writes into its staging folder.
  const auto staging_has_frames = [&] {
    for (const auto& entry : fs::directory_iterator(tmp.path())) {
      if (entry.path().filename().string().rfind(".frames.partial-", 0) == 0 && !fs::is_empty(entry.path())) return true;
    }
    return false;
  };
  for (int i = 0; i < 600 && !staging_has_frames(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(staging_has_frames()) << ReadText(tmp / "log");
  ::kill(ulr, SIGTERM);
  EXPECT_EQ(WaitFor(ulr, 20), 128 + SIGTERM) << ReadText(tmp / "log");
  ExpectNothingWritten(tmp / "frames");
}

TEST(Cli, ImportPszRefusesWhatIsNotAProject) {
  TempDir tmp;
  std::ofstream(tmp / "scan.psz") << "not a zip";
  const CommandResult r = Ulr("import-psz " + (tmp / "scan.psz").string() + " " + (tmp / "out").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("scan.psz: not a readable zip archive"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp / "out"));
  EXPECT_EQ(Ulr("import-psz --help").exit_code, 0);
  const CommandResult chunk = Ulr("import-psz " + (tmp / "scan.psz").string() + " " + (tmp / "out").string() +
                                  " --chunk -5");
  EXPECT_EQ(chunk.exit_code, 1);
  EXPECT_NE(chunk.output.find("--chunk: a chunk id (0 or more), or -1 for the active chunk; not -5"), std::string::npos)
      << chunk.output;
}

// Every input problem is found before COLMAP runs: a stand-in colmap that records each
// call is never called, and the one error lists each problem with its file.
TEST(Cli, ReconstructChecksEveryInputBeforeColmapRuns) {
  TempDir tmp;
  WriteNoisePhotos(tmp / "photos", 4, 64, 48);
  fs::create_directories(tmp / "masks");
  ulr::Image mask(64, 48, 1, 0.0f);
  ulr::WriteImage(tmp / "masks/noise_0.png", mask);                       // stem.png: found
  ulr::WriteImage(tmp / "masks/noise_1_mask.png", ulr::Image(32, 24, 1));  // the wrong size
  const fs::path colmap = tmp / "colmap";
  std::ofstream(colmap) << "#!/bin/sh\necho \"$@\" >> " << (tmp / "colmap-calls").string()
                        << "\necho 'COLMAP 3.8 -- Structure-from-Motion and Multi-View Stereo'\n"
                           "echo '(Commit Unknown on Unknown without CUDA)'\n";
  fs::permissions(colmap, fs::perms::owner_all);
  const CommandResult r =
      Ulr("reconstruct " + (tmp / "photos").string() + " " + (tmp / "out").string() + " --masks " +
              (tmp / "masks").string() + " --mesh " + (tmp / "missing.ply").string() + " --workspace " +
              (tmp / "masks/ws").string(),
          "ULR_COLMAP=" + colmap.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_FALSE(fs::exists(tmp / "colmap-calls")) << "colmap ran before the inputs were checked";
  for (const std::string& expected :
       {std::string("no mask for noise_2.png"), std::string("no mask for noise_3.png"),
        (tmp / "masks/noise_1_mask.png").string() + ": mask is 32x24", (tmp / "missing.ply").string(),
        std::string("the workspace is inside the mask folder"), std::string("5 problems")}) {
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << " in:\n" << r.output;
  }
  ExpectNothingWritten(tmp / "out");
  EXPECT_FALSE(fs::exists(tmp / "masks/ws"));
}
