#pragma once
// Runs the boomgov command as a user does (a shell, stderr folded into the output) and reads
// the files it writes: the CLI tests' one way of doing both.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace boomgov::testing {

struct Result {
  int exit_code;
  std::string output;
};

inline Result boomgov_command(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}
inline Result boomgov(const std::string& arguments) { return boomgov_command(std::string(BOOMGOV_CLI) + " " + arguments); }

// The same, run from `directory` (as `cd DIRECTORY && boomgov ...`).
inline Result boomgov_in(const std::string& directory, const std::string& arguments) {
  return boomgov_command("cd '" + directory + "' && " + std::string(BOOMGOV_CLI) + " " + arguments);
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace boomgov::testing
