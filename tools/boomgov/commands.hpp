#pragma once
// The boomgov subcommands: each registers its options on the CLI11 app and runs when chosen.

#include <CLI/CLI.hpp>

namespace boomgov::cli {

void add_run_command(CLI::App& app);
void add_compile_command(CLI::App& app);
void add_design_command(CLI::App& app);
void add_campaign_command(CLI::App& app);

}  // namespace boomgov::cli
