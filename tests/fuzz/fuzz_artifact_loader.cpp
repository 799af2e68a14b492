// libFuzzer target: parse_artifact never throws, and what it accepts serialises and parses again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "boomgov/runtime/artifact.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  boomgov::Artifact artifact;
  std::string error;
  if (!boomgov::parse_artifact(text, "fuzz.json", artifact, error)) return 0;
  boomgov::Artifact again;
  if (!boomgov::parse_artifact(boomgov::serialize_artifact(artifact), "again.json", again, error)) std::abort();
  return 0;
}
