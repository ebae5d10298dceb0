// A command-line switch written as 0 or 1 (`--discriminator-decay 0`), its default shown in the
// help. CLI11 reads any number into a bool, so `--discriminator-decay 2` would quietly mean
// "on": check_values (cli_values.hpp) refuses everything but 0 and 1 before anything runs.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace hoil::examples {

inline CLI::Option* add_switch(CLI::App& app, const std::string& name, bool& value, const std::string& description) {
  return app.add_option(name, value, description)->capture_default_str();
}

}  // namespace hoil::examples
