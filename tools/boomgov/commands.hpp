#pragma once
// The boomgov subcommands: each registers its options on the CLI11 app and runs when chosen.

#include <CLI/CLI.hpp>

namespace boomgov::cli {

void add_run_command(CLI::App& app);
void add_compile_command(CLI::App& app);
void add_design_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_octomap_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_keygen_command(CLI::App& app);

// Thrown by a command that finished but must end with this exit status (verify: 3 = intrusion).
struct ExitStatus {
  int code;
};
void add_campaign_command(CLI::App& app);

}  // namespace boomgov::cli
