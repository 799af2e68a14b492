// libFuzzer target: the trajectory CSV reader (boomgov verify's input) must answer any text with
// a table or a TrajectoryFormatError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "boomgov/report/trajectory_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const boomgov::report::TrajectoryTable table = boomgov::report::parse_trajectory_csv(text, "fuzz.csv");
    (void)table;
  } catch (const boomgov::report::TrajectoryFormatError&) {
    // The documented answer to bad input; anything else escaping is a finding.
  }
  return 0;
}
