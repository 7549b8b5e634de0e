// The `ulr` command: the table of subcommands (pipeline/cli), the options every command
// takes, and the one place library errors (ulr::Error) are reported.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/image/image.h"
#include "pipeline/cli/command.h"
#include "pipeline/interrupt.h"
#include "pipeline/progress.h"

int main(int argc, char** argv) {
  ulr::InstallInterruptHandlers();
  CLI::App app{
      "ulr: photographs of an object -> an unstructured lumigraph, rendered so gloss and metal "
      "look as they did in the room."};
  app.require_subcommand(1);
  app.fallthrough();  // -q works after the subcommand too
  app.set_version_flag("--version", std::string("ulr ") + ULR_VERSION);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress on stderr");
  double max_image_megapixels = 0;
  app.add_option("--max-image-megapixels", max_image_megapixels,
                 "Refuse images declaring more pixels than this, before decoding (default: sized to this "
                 "machine's memory, " + ulr::Fixed(static_cast<double>(ulr::DefaultImagePixelLimit()) / 1e6, 0) + " MP here)")
      ->check(CLI::Range(0.0, 1e6));
  ulr::cli::Commands commands;
  ulr::cli::AddCaptureCommands(app, commands);
  ulr::cli::AddShowCommands(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);  // 0 for --help, 2 for usage errors
  }
  ulr::Progress::SetQuiet(quiet);

  try {
    if (max_image_megapixels > 0) ulr::SetImagePixelLimit(static_cast<uint64_t>(max_image_megapixels * 1e6));
    for (const ulr::cli::Command& command : commands) {
      if (command.app->parsed()) command.run(std::cout);
    }
  } catch (const ulr::Interrupted& e) {
    std::cerr << "ulr: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const std::filesystem::filesystem_error& e) {
    // A library's raw text ("filesystem error: cannot ...: [path]") as ulr says it: the
    // file, then what is wrong.
    std::cerr << "ulr: error: " << (e.path1().empty() ? std::string("(no path)") : e.path1().string()) << ": "
              << e.code().message() << (e.path2().empty() ? "" : " (and " + e.path2().string() + ")") << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ulr: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
