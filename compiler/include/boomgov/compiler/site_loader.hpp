#pragma once

#include <stdexcept>
#include <string>

#include "boomgov/compiler/site.hpp"

namespace boomgov {

// Bad input: the message is one line, "FILE:LINE: FIELD: problem".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads and validates a site file; throws InputError naming the file, the field and the problem.
Site load_site(const std::string& path);
Site parse_site(const std::string& yaml_text, const std::string& path_for_messages);

}  // namespace boomgov
