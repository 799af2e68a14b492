// boomgov: compile a site into a constraint artifact, govern the crane through its scenarios.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "boomgov/compiler/site_loader.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"boomgov - constraint control of a boom crane (Explicit Reference Governor over an LQR)"};
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 done; 1 internal error; 2 bad input (one line names the file and field; for run also a\n"
      "start the governor refuses); 3 a limit was broken (run: a violation on the plant; verify: an intrusion\n"
      "into the geometry); 4 run: the plant left the model's domain (the simulation failed).");
  boomgov::cli::add_compile_command(app);
  boomgov::cli::add_run_command(app);
  boomgov::cli::add_design_command(app);
  boomgov::cli::add_plan_command(app);
  boomgov::cli::add_compare_command(app);
  boomgov::cli::add_octomap_command(app);
  boomgov::cli::add_verify_command(app);
  boomgov::cli::add_campaign_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const boomgov::cli::ExitStatus& status) {
    return status.code;
  } catch (const boomgov::InputError& e) {
    std::cerr << "boomgov: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "boomgov: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
