// An option whose value is one of a library's named choices (an enum): the command line
// gives the name, the library's own parser turns it into the value while the command line
// is read, and its message (naming the choices) is what a wrong name gets.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "io/core/error.h"

namespace ulr::cli {

template <class Value, class Parse>
CLI::Option* AddNamedOption(CLI::App* command, const std::string& flag, Value& value, Parse parse,
                            const std::string& default_name, const std::string& help) {
  // CLI11 names the option before the message; the library's own message names it too.
  CLI::Validator known(
      [parse, prefix = flag + ": "](std::string& name) {
        try {
          parse(name);
          return std::string();
        } catch (const Error& e) {
          const std::string message = e.what();
          return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
        }
      },
      "NAME");
  return command->add_option_function<std::string>(flag, [&value, parse](const std::string& name) { value = parse(name); },
                                                   help)
      ->check(known)
      ->default_str(default_name);
}

}  // namespace ulr::cli
