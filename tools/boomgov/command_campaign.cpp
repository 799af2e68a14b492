// boomgov campaign: the randomised safety campaign of docs/robustness.md.
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

#include "boomgov/campaign/campaign.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "commands.hpp"
#include "output_directory.hpp"

namespace boomgov::cli {
namespace {

struct CampaignOptions {
  campaign::CampaignSettings settings;
  std::vector<int> boxes{1, 8};
  std::vector<double> mass_scale{1.0, 1.0}, rope_scale{1.0, 1.0};
  std::vector<double> pitch_deg;  // empty: the site's whole pitch range
  double noise_angle_deg = 0.0, noise_rate_deg = 0.0, tighten_noise_deg = 0.0;
  std::string output = "out/campaign";
  bool quiet = false;
};

void run(CampaignOptions options) {
  constexpr double deg = std::numbers::pi / 180.0;
  campaign::CampaignSettings& s = options.settings;
  if (options.boxes.size() != 2 || options.boxes[0] < 0 || options.boxes[1] < options.boxes[0])
    throw InputError("--boxes: expected MIN MAX with 0 <= MIN <= MAX");
  if (options.mass_scale.size() != 2 || options.mass_scale[0] <= 0.0 || options.mass_scale[1] < options.mass_scale[0])
    throw InputError("--mass-scale: expected LO HI with 0 < LO <= HI");
  if (options.rope_scale.size() != 2 || options.rope_scale[0] <= 0.0 || options.rope_scale[1] < options.rope_scale[0])
    throw InputError("--rope-scale: expected LO HI with 0 < LO <= HI");
  if (!options.pitch_deg.empty()) {
    if (options.pitch_deg.size() != 2 || !(options.pitch_deg[0] < options.pitch_deg[1]) || options.pitch_deg[0] < 0.0 ||
        options.pitch_deg[1] > 180.0)
      throw InputError("--pitch: expected LO HI [deg] with 0 <= LO < HI <= 180");
    s.pitch_min = options.pitch_deg[0] * deg, s.pitch_max = options.pitch_deg[1] * deg;
  }
  s.min_boxes = options.boxes[0], s.max_boxes = options.boxes[1];
  s.mass_scale_min = options.mass_scale[0], s.mass_scale_max = options.mass_scale[1];
  s.rope_scale_min = options.rope_scale[0], s.rope_scale_max = options.rope_scale[1];
  s.noise_angle = options.noise_angle_deg * deg;
  s.noise_rate = options.noise_rate_deg * deg;
  s.tighten_noise = options.tighten_noise_deg * deg;
  if (s.tighten_force > 0.0 || s.tighten_noise > 0.0) {
    try {
      campaign::tighten_for(campaign::random_site(1, 1, 1), s.tighten_force, s.tighten_noise);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--tighten-wind/--tighten-noise: ") + e.what());
    }
  }
  const bool quiet = options.quiet;
  const campaign::CampaignResult result = campaign::run_campaign(s, [quiet](int done, int total, int violations) {
    if (!quiet) std::cerr << "\r  sites " << done << "/" << total << ", maneuvers with a violation: " << violations << std::flush;
  });
  if (!quiet) std::cerr << "\n";
  write_files(options.output, {{"maneuvers.csv", campaign::campaign_csv(result)},
                               {"summary.json", campaign::campaign_json(result)}});
  std::cout << campaign::campaign_table(result);
  std::cout << "  wrote " << options.output << "/{maneuvers.csv, summary.json}\n";
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  campaign::CampaignSettings& s = o->settings;
  CLI::App* cmd = app.add_subcommand("campaign", "Randomised safety campaign: random sites and maneuvers, governed on the exact plant");
  cmd->add_option("--seed", s.seed, "Seed of everything random")->capture_default_str();
  cmd->add_option("--sites", s.sites, "Random sites")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--first-site", s.first_site, "Index of the first site (replays one site of a larger campaign)")->check(CLI::Range(0, 100000000))->capture_default_str();
  cmd->add_option("--maneuvers-per-site", s.maneuvers_per_site, "Start/goal pairs per site")->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_option("--threads", s.threads, "Worker threads (0: one per core)")->check(CLI::Range(0, 1024))->capture_default_str();
  cmd->add_option("--boxes", o->boxes, "Boxes per site: MIN MAX")->expected(2)->capture_default_str();
  cmd->add_option("--pitch", o->pitch_deg, "Draw start and goal pitch in LO HI only [deg] (default: the site's whole range, up to the ground)")->expected(2);
  cmd->add_option("--duration", s.duration, "Longest maneuver [s] (a run ends once the goal is reached)")->check(CLI::Range(1.0, 1e4))->capture_default_str();
  cmd->add_option("--mass-scale", o->mass_scale, "Plant payload mass / compiled one, uniform in LO HI")->expected(2)->capture_default_str();
  cmd->add_option("--rope-scale", o->rope_scale, "Plant rope length / compiled one, uniform in LO HI")->expected(2)->capture_default_str();
  cmd->add_option("--wind", s.wind, "Mean wind force on the payload, uniform in [0, F] per maneuver [N]")->check(CLI::Range(0.0, 1e3))->capture_default_str();
  cmd->add_option("--gust", s.gust, "Gust bound on top of the mean wind [N]")->check(CLI::Range(0.0, 1e3))->capture_default_str();
  cmd->add_option("--noise-angle", o->noise_angle_deg, "Measured angle noise bound (uniform) [deg]")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  cmd->add_option("--noise-rate", o->noise_rate_deg, "Measured rate noise bound (uniform) [deg/s]")->check(CLI::Range(0.0, 100.0))->capture_default_str();
  cmd->add_option("--tighten-wind", s.tighten_force, "Tighten the constraints for a wind bound (mean + gust) [N]")->check(CLI::Range(0.0, 1e3))->capture_default_str();
  cmd->add_option("--tighten-noise", o->tighten_noise_deg, "Tighten the constraints for an angle noise bound [deg]")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "No progress line");
  cmd->add_option("-o,--output", o->output, "Output directory")->capture_default_str();
  cmd->callback([o] { run(*o); });
}

}  // namespace boomgov::cli
