// terminal_table: the run's short table says what a negative dynamic safety margin means in the
// site's margin mode (docs/formats.md, summary.json governor_negative_margin).
#include <gtest/gtest.h>

#include "boomgov/report/run_report.hpp"

namespace boomgov::report {
namespace {

TEST(RunReport, ANegativeMarginLineSaysWhatItMeansInEachMode) {
  SimulationResult result;
  RunDescription run{"site", "scenario", "erg", "exact", SafetyLimits{}, 10.0, "", {}};
  EXPECT_EQ(terminal_table(run, result).find("safety margin negative"), std::string::npos) << "printed with none";
  result.governor_negative_margin_steps = 12;
  result.governor_negative_margin_longest = 0.05;
  const std::string lyapunov = terminal_table(run, result);
  EXPECT_NE(lyapunov.find("safety margin negative in 12 governor steps (longest 0.05 s): the state was outside a level set at v"),
            std::string::npos)
      << lyapunov;
  run.predictive_margin = true;
  const std::string predictive = terminal_table(run, result);
  EXPECT_NE(predictive.find("safety margin negative in 12 governor steps (longest 0.05 s): the prediction from the state with v "
                            "held broke a constraint, left v's side of the gap or ended outside a level set"),
            std::string::npos)
      << predictive;
}

}  // namespace
}  // namespace boomgov::report
