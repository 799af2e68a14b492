#pragma once
// The boomgov subcommands: each registers its options on the CLI11 app and runs when chosen.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "exit_codes.hpp"

namespace boomgov::cli {

void add_run_command(CLI::App& app);
void add_compile_command(CLI::App& app);
void add_design_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_octomap_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_keygen_command(CLI::App& app);

void add_campaign_command(CLI::App& app);

// Thrown by a command that finished but must end with this exit status (exit_codes.hpp).
struct ExitStatus {
  int code;
};

// An option's check: a whole number in [0, max] written as decimal digits, so that "-1" (which
// an unsigned conversion wraps) and "1e23" (which it saturates) are refused, not turned into a
// seed. Empty when fine, else the problem (CLI11 validator convention).
inline CLI::Validator whole_number(std::uint64_t max) {
  return CLI::Validator(
      [max](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || (text.size() == 20 && text > "18446744073709551615") || std::stoull(text) > max)
          return "must be a whole number from 0 to " + std::to_string(max) + ", got '" + text + "'";
        return "";
      },
      "UINT<=" + std::to_string(max));
}

// An option's check: a finite number above 0 (CLI11's PositiveNumber prints its range's upper
// end, DBL_MAX, in full 309 digits).
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || !(value > 0.0))
          return "must be a number above 0, got '" + text + "'";
        return "";
      },
      "POSITIVE");
}

}  // namespace boomgov::cli
