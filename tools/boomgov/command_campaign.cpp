// boomgov campaign: the randomised safety campaign of docs/robustness.md.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "boomgov/campaign/campaign.hpp"
#include "boomgov/campaign/campaign_shards.hpp"
#ifdef BOOMGOV_HAVE_MPI
#include "boomgov/campaign/campaign_mpi.hpp"
#endif
#include "boomgov/compiler/input_error.hpp"
#include "boomgov/compiler/tightening.hpp"
#include "boomgov/runtime/files.hpp"
#include "boomgov/runtime/units.hpp"
#include "commands.hpp"
#include "output_directory.hpp"

namespace boomgov::cli {
namespace {

struct CampaignOptions {
  campaign::CampaignSettings settings;
  std::vector<int> boxes{1, 8};
  std::vector<double> mass_scale{1.0, 1.0}, rope_scale{1.0, 1.0}, gust_band{WindSettings{}.band_lo, WindSettings{}.band_hi};
  std::vector<double> pitch_deg;  // empty: the site's whole pitch range
  std::vector<double> torque_limit;  // U3 U4 [N m], empty: none
  double noise_angle_deg = 0.0, noise_rate_deg = 0.0, tighten_noise_deg = 0.0, tighten_noise_rate_deg = 0.0, tighten_rope_pct = 0.0;
  double payload_accuracy_pct = 5.0;
  std::string margin = "lyapunov";
  std::string governor = "erg";
  std::string lyapunov = "pitch_table";
  std::string output = "out/campaign";
  std::string shard;  // "K/N"
  bool mpi = false;
  bool quiet = false;
};

// "K/N" with 0 <= K < N.
void parse_shard(const std::string& text, campaign::CampaignSettings& s) {
  int k = -1, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || n > 100000 || k < 0 || k >= n)
    throw InputError("--shard: expected K/N with 0 <= K < N <= 100000, got '" + text + "'");
  s.shard_index = k, s.shard_count = n;
}

void refuse_empty(const campaign::CampaignResult& result) {
  const campaign::CampaignTotals t = campaign::totals(result);
  if (t.ran > 0) return;
  // The commonest reason a site was rejected, which is what to change.
  std::string why;
  int most = 0;
  for (const auto& [reason, n] : result.rejections)
    if (n > most) most = n, why = reason;
  throw InputError("campaign: no maneuver ran (" + std::to_string(result.sites_compiled) + " sites compiled, " +
                   std::to_string(result.sites_rejected) + " drawn and rejected, " + std::to_string(t.maneuvers) +
                   " maneuvers drawn): the options leave no feasible site or start and goal" +
                   (why.empty() ? std::string() : "; most sites: " + why) + "; nothing written");
}

void write_campaign(const std::string& output, const campaign::CampaignResult& result, bool with_shard) {
  std::vector<std::pair<std::string, std::string>> files = {{"maneuvers.csv", campaign::campaign_csv(result)},
                                                            {"summary.json", campaign::campaign_json(result)}};
  if (with_shard) files.emplace_back("shard.json", campaign::shard_json(result));
  write_directory(output, files);
  std::cout << campaign::campaign_table(result);
  std::cout << "  wrote " << output << "/{maneuvers.csv, summary.json" << (with_shard ? ", shard.json" : "") << "}\n";
}

void run(CampaignOptions options) {
  constexpr double deg = std::numbers::pi / 180.0;
  check_outputs({}, {}, {{"-o", options.output}});
  campaign::CampaignSettings& s = options.settings;
  // CLI11's range checks let NaN through (every comparison with it is false): refuse it, and
  // infinities, here, before any of it reaches a draw or a container size.
  const std::pair<const char*, std::vector<double>> numbers[] = {
      {"--mass-scale", options.mass_scale},
      {"--rope-scale", options.rope_scale},
      {"--pitch", options.pitch_deg},
      {"--torque-limit", options.torque_limit},
      {"--duration", {s.duration}},
      {"--wind", {s.wind}},
      {"--gust", {s.gust}},
      {"--gust-band", options.gust_band},
      {"--noise-angle", {options.noise_angle_deg}},
      {"--noise-rate", {options.noise_rate_deg}},
      {"--tighten-wind", {s.tighten_force}},
      {"--tighten-noise", {options.tighten_noise_deg}},
      {"--tighten-noise-rate", {options.tighten_noise_rate_deg}},
      {"--tighten-rope", {options.tighten_rope_pct}},
      {"--payload-accuracy", {options.payload_accuracy_pct}}};
  for (const auto& [name, values] : numbers)
    for (const double v : values)
      if (!std::isfinite(v)) throw InputError(std::string(name) + ": must be a finite number, got " + std::to_string(v));
  // What was given, for the range errors below: ", got 1 0.5".
  auto got = [](const auto& values) {
    std::string out = ", got";
    for (const auto v : values) {
      char number[32];
      std::snprintf(number, sizeof number, " %g", static_cast<double>(v));
      out += number;
    }
    return out;
  };
  if (options.boxes.size() != 2 || options.boxes[0] < 0 || options.boxes[1] < options.boxes[0])
    throw InputError("--boxes: expected MIN MAX with 0 <= MIN <= MAX" + got(options.boxes));
  if (options.mass_scale.size() != 2 || options.mass_scale[0] <= 0.0 || options.mass_scale[1] < options.mass_scale[0])
    throw InputError("--mass-scale: expected LO HI with 0 < LO <= HI" + got(options.mass_scale));
  if (options.rope_scale.size() != 2 || options.rope_scale[0] <= 0.0 || options.rope_scale[1] < options.rope_scale[0])
    throw InputError("--rope-scale: expected LO HI with 0 < LO <= HI" + got(options.rope_scale));
  if (options.gust_band.size() != 2 || options.gust_band[0] <= 0.0 || options.gust_band[1] < options.gust_band[0] || options.gust_band[1] > 100.0)
    throw InputError("--gust-band: expected LO HI [Hz] with 0 < LO <= HI <= 100" + got(options.gust_band));
  s.gust_band_lo = options.gust_band[0], s.gust_band_hi = options.gust_band[1];
  if (!options.pitch_deg.empty()) {
    if (options.pitch_deg.size() != 2 || !(options.pitch_deg[0] < options.pitch_deg[1]) || options.pitch_deg[0] < 0.0 ||
        options.pitch_deg[1] > 180.0)
      throw InputError("--pitch: expected LO HI [deg] with 0 <= LO < HI <= 180" + got(options.pitch_deg));
    s.pitch_min = options.pitch_deg[0] * deg, s.pitch_max = options.pitch_deg[1] * deg;
  }
  if (!options.torque_limit.empty()) {
    if (options.torque_limit.size() != 2 || options.torque_limit[0] < 0.0 || options.torque_limit[1] < 0.0)
      throw InputError("--torque-limit: expected U3 U4 [N m], each > 0 or 0 for none" + got(options.torque_limit));
    s.torque_u3 = options.torque_limit[0], s.torque_u4 = options.torque_limit[1];
  }
  s.min_boxes = options.boxes[0], s.max_boxes = options.boxes[1];
  s.mass_scale_min = options.mass_scale[0], s.mass_scale_max = options.mass_scale[1];
  s.rope_scale_min = options.rope_scale[0], s.rope_scale_max = options.rope_scale[1];
  s.payload_accuracy = options.payload_accuracy_pct / 100.0;
  s.predictive = options.margin == "predictive";
  s.assisted = options.governor == "assisted";
  // The predictive margin needs the pitch table (as the site loader rules): its default there.
  if (s.predictive && options.lyapunov == "design_pitch")
    throw InputError("--lyapunov design_pitch: the predictive margin needs pitch_table (its terminal level sets certified at every applied pitch)");
  s.pitch_table = options.lyapunov != "design_pitch";
  s.noise_angle = options.noise_angle_deg * deg;
  s.noise_rate = options.noise_rate_deg * deg;
  s.tighten_noise = options.tighten_noise_deg * deg;
  s.tighten_noise_rate = options.tighten_noise_rate_deg * deg;
  s.tighten_rope = options.tighten_rope_pct / 100.0;
  if (s.payload_unknown && !(s.mass_scale_max <= 3.0 * s.mass_scale_min))
    throw InputError("--payload-unknown: --mass-scale HI may be at most 3 LO (one measurement to +-50 %), got " + number_text(s.mass_scale_min) +
                     " " + number_text(s.mass_scale_max));
  if (campaign::tightens(s) || s.payload_unknown) {
    try {
      tightening_for(campaign::declaring(campaign::campaign_site(s, campaign::random_site(1, 1, 1)), s));
    } catch (const InputError& e) {
      // "campaign site 1: uncertainty: ..." names no file: say which options it comes from.
      const std::string line = e.what();
      const std::string options = std::string(s.payload_unknown ? "--payload-unknown with --mass-scale" : "") +
                                  (s.payload_unknown && campaign::tightens(s) ? " and " : "") +
                                  (campaign::tightens(s) ? "--tighten-wind/--tighten-noise/--tighten-noise-rate/--tighten-rope" : "");
      throw InputError(options + ": " + line.substr(line.find("uncertainty: ") + 13));
    }
  }
  if (!options.shard.empty()) parse_shard(options.shard, s);
  if (options.mpi && !options.shard.empty()) throw InputError("--mpi and --shard: the ranks are the shards, give one of them");
  const bool quiet = options.quiet;
  const campaign::CampaignProgress progress = [quiet](int done, int total, int violations) {
    if (!quiet) std::cerr << "\r  sites " << done << "/" << total << ", maneuvers with a violation: " << violations << std::flush;
  };
  if (options.mpi) {
#ifdef BOOMGOV_HAVE_MPI
    const campaign::MpiCampaign mpi = campaign::run_campaign_mpi(s, progress);
    if (!mpi.root) return;  // rank 0 writes
    if (!quiet) std::cerr << "\n";
    std::cout << "  MPI: " << mpi.ranks << (mpi.ranks == 1 ? " rank" : " ranks") << ", each a shard of the sites\n";
    refuse_empty(mpi.result);
    write_campaign(options.output, mpi.result, false);
    return;
#else
    throw InputError("--mpi: this boomgov was built without MPI (install libopenmpi-dev and rebuild)");
#endif
  }
  const campaign::CampaignResult result = campaign::run_campaign(s, progress);
  if (!quiet) std::cerr << "\n";
  // A campaign that ran nothing proves nothing: refused, nothing written (a shard may run
  // nothing, its merge may not).
  if (s.shard_count <= 1) refuse_empty(result);
  write_campaign(options.output, result, s.shard_count > 1);
}

// A shard of 10^6 maneuvers writes about 0.9 GB of shard.json.
constexpr std::size_t kMaxShardBytes = 2048 * kMebibyte;

struct MergeOptions {
  std::vector<std::string> directories;
  std::string output;
};

void merge(const MergeOptions& options) {
  std::vector<std::string> inputs;
  for (const std::string& directory : options.directories) inputs.push_back(directory + "/shard.json");
  check_outputs(inputs, {}, {{"-o", options.output}});  // the merge may not replace a shard it reads
  std::vector<campaign::CampaignResult> shards;
  for (const std::string& directory : options.directories) {
    const std::string path = directory + "/shard.json";
    std::string text, error;
    if (!read_regular_file(path, "shard file", kMaxShardBytes, text, error))
      throw InputError(error + " (a directory written by boomgov campaign --shard K/N?)");
    campaign::CampaignResult shard;
    if (!campaign::parse_shard_json(text, path, shard, error)) throw InputError(error);
    shards.push_back(std::move(shard));
  }
  campaign::CampaignResult merged;
  std::string error;
  if (!campaign::merge_shards(shards, merged, error)) throw InputError("campaign merge: " + error);
  refuse_empty(merged);
  write_campaign(options.output, merged, false);
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  campaign::CampaignSettings& s = o->settings;
  CLI::App* cmd = app.add_subcommand("campaign", "Randomised safety campaign: random sites and maneuvers, governed on the exact plant");
  cmd->add_option("--seed", s.seed, "Seed of everything random")->check(whole_number(UINT64_MAX))->capture_default_str();
  cmd->add_option("--sites", s.sites, "Random sites")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--first-site", s.first_site, "Index of the first site (replays one site of a larger campaign)")->check(CLI::Range(0, 100000000))->capture_default_str();
  cmd->add_option("--maneuvers-per-site", s.maneuvers_per_site, "Start/goal pairs per site")->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_option("--threads", s.threads, "Worker threads (0: one per core)")->check(CLI::Range(0, 1024))->capture_default_str();
  cmd->add_option("--boxes", o->boxes, "Boxes per site: MIN MAX")->expected(2)->capture_default_str();
  cmd->add_option("--pitch", o->pitch_deg, "Draw start and goal pitch in LO HI only [deg] (default: the site's whole range, up to the ground)")->expected(2);
  cmd->add_option("--duration", s.duration, "Longest maneuver [s] (a run ends once the goal is reached)")->check(CLI::Range(1.0, 1e4))->capture_default_str();
  cmd->add_option("--mass-scale", o->mass_scale, "Plant payload mass / compiled one, uniform in LO HI")->expected(2)->capture_default_str();
  CLI::Option* accuracy = cmd->add_option("--payload-accuracy", o->payload_accuracy_pct,
                  "The runtime is told each payload as a load cell measures it, to +-PCT % (uniform); the sites are compiled for it [%]")
      ->check(CLI::Range(0.0, 20.0))->capture_default_str();
  cmd->add_flag("--payload-nominal", s.payload_nominal,
                "Tell the runtime the nominal payload whatever the plant carries (sites without a payload range): the baseline before the payload input")
      ->excludes(accuracy);
  cmd->add_flag("--payload-unknown", s.payload_unknown,
                "Robust mode: no measurement; the sites declare the --mass-scale range as one measurement, its harmonic mean to +-(HI - LO) / (HI + LO), which every lift is told")
      ->excludes(accuracy)
      ->excludes("--payload-nominal");
  cmd->add_option("--rope-scale", o->rope_scale, "Plant rope length / compiled one, uniform in LO HI")->expected(2)->capture_default_str();
  cmd->add_option("--wind", s.wind, "Mean wind force on the payload, uniform in [0, F] per maneuver [N]")->check(CLI::Range(0.0, 1e3))->capture_default_str();
  cmd->add_option("--gust", s.gust, "Gust bound on top of the mean wind [N]")->check(CLI::Range(0.0, 1e3))->capture_default_str();
  cmd->add_option("--gust-band", o->gust_band, "The gust's frequencies, uniform in LO HI [Hz] (a narrow band at the swing frequency, ~0.5 Hz, pumps the load most)")->expected(2)->capture_default_str();
  cmd->add_option("--noise-angle", o->noise_angle_deg, "Measured angle noise bound (uniform) [deg]")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  cmd->add_option("--noise-rate", o->noise_rate_deg, "Measured rate noise bound (uniform) [deg/s]")->check(CLI::Range(0.0, 100.0))->capture_default_str();
  cmd->add_option("--tighten-wind", s.tighten_force, "The sites declare this wind bound (mean + gust) [N]: the compiler tightens for it")->check(CLI::Range(0.0, 1e3))->capture_default_str();
  cmd->add_option("--tighten-noise", o->tighten_noise_deg, "Tighten the constraints for an angle noise bound [deg]")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  cmd->add_option("--tighten-noise-rate", o->tighten_noise_rate_deg, "The sites declare this rate noise bound [deg/s] (uncertainty.noise.rate): tightened through the loop's gain")->check(CLI::Range(0.0, 100.0))->capture_default_str();
  cmd->add_option("--tighten-rope", o->tighten_rope_pct, "Tighten the constraints for a rope length tolerance [%]")->check(CLI::Range(0.0, 50.0))->capture_default_str();
  cmd->add_option("--torque-limit", o->torque_limit, "Actuator limits |u3| <= U3, |u4| <= U4 of every random site [N m] (0: none)")->expected(2);
  cmd->add_flag("--integral", s.integral, "Integral action (LQI) in every site's inner loop (controller.integral, docs/erg.md)");
  cmd->add_option("--margin", o->margin, "Every site's dynamic safety margin (erg.margin): lyapunov (the paper's) or predictive")
      ->check(CLI::IsMember({"lyapunov", "predictive"}))
      ->capture_default_str();
  cmd->add_option("--lyapunov", o->lyapunov,
                  "Every site's Lyapunov matrices (compiler.lyapunov): pitch_table (certified over the pitch range, docs/erg.md; required by "
                  "--margin predictive) or design_pitch (one P per constraint designed at 60 deg, the paper's)")
      ->check(CLI::IsMember({"design_pitch", "pitch_table"}))
      ->capture_default_str();
  cmd->add_option("--governor", o->governor,
                  "erg (the plain governor) or assisted (each maneuver governed along a path planned for it, as 'run --governor assisted'; "
                  "the plain governor where no path is found, recorded)")
      ->check(CLI::IsMember({"erg", "assisted"}))
      ->capture_default_str();
  cmd->add_option("--erg-k", s.erg_k, "Every site's DSM gain erg.k, at most 100 (0: the site's own, 30)")->check(CLI::Range(0.0, 100.0))->capture_default_str();
  cmd->add_option("--shard", o->shard, "Run only shard K of N (sites i with i mod N = K); merge with 'campaign merge'");
  cmd->add_flag("--mpi", o->mpi, "Spread the sites over the MPI ranks (mpirun -n N boomgov campaign --mpi ...); rank 0 writes");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress line");
  cmd->add_option("-o,--output", o->output, "Output directory")->capture_default_str();

  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge_cmd = cmd->add_subcommand("merge", "Merge the outputs of 'campaign --shard K/N' runs into the unsharded campaign's files");
  merge_cmd->add_option("directories", m->directories, "The shards' output directories, one per shard")->required();
  merge_cmd->add_option("-o,--output", m->output, "Output directory")->required();
  merge_cmd->callback([m] { merge(*m); });
  cmd->callback([o, merge_cmd] {
    if (!merge_cmd->parsed()) run(*o);
  });
}

}  // namespace boomgov::cli
