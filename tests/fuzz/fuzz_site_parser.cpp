// libFuzzer target: the site parser must answer any text with a Site or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "boomgov/compiler/site_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const boomgov::Site site = boomgov::parse_site(text, "fuzz.yaml");
    (void)site;
  } catch (const boomgov::InputError&) {
    // The documented answer to bad input; anything else escaping is a finding.
  }
  return 0;
}
