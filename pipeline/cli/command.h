// The subcommands of `ulr` as a table: each adds its options (bound to its own options
// struct) to the command line and runs its library call, writing the call's summary.
// main.cpp parses and runs the one given.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace ulr::cli {

struct Command {
  CLI::App* app = nullptr;                  // the subcommand; its options write into the command's state
  std::function<void(std::ostream&)> run;   // the library call, its summary written to the stream
};
using Commands = std::vector<Command>;

// Adds subcommand `name` running `run(options, out)` over an options struct it owns; returns
// the subcommand and the options for the caller to bind the command line to.
template <class Options, class Run>
std::pair<CLI::App*, Options*> AddCommand(CLI::App& app, Commands& commands, const std::string& name,
                                          const std::string& description, Run run) {
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(name, description);
  commands.push_back({command, [options, run](std::ostream& out) { run(*options, out); }});
  return {command, options.get()};
}

// From photos or projects to a bundle: synth, reconstruct, import-psz, import-colmap;
// appearance (a bundle's photo gains).
void AddCaptureCommands(CLI::App& app, Commands& commands);
// From a bundle to pictures, scores and pages: info, preview, render, eval, bench, view,
// export-web.
void AddShowCommands(CLI::App& app, Commands& commands);

}  // namespace ulr::cli
