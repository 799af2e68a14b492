// libFuzzer target: parse_artifact never throws, and what it accepts serialises and parses again.
// Raw bytes almost never carry a matching payload_hash, so a JSON object is also re-sealed with
// its true hash and parsed again: that reaches the field checks behind the integrity check.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/content_hash.hpp"

namespace {

void parse_and_round_trip(const std::string& text) {
  boomgov::Artifact artifact;
  std::string error;
  if (!boomgov::parse_artifact(text, "fuzz.json", artifact, error)) {
    if (error.empty()) std::abort();  // a refusal always says why
    return;
  }
  boomgov::Artifact again;
  if (!boomgov::parse_artifact(boomgov::serialize_artifact(artifact), "again.json", again, error)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  parse_and_round_trip(text);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_object()) {
    j.erase("payload_hash");
    j["payload_hash"] = boomgov::content_hash(j.dump());
    parse_and_round_trip(j.dump());
  }
  return 0;
}
