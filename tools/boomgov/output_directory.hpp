#pragma once
// Writing a command's result files: all content is produced first, then each file is written
// atomically, so an error never leaves a partial file behind.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/report/plot.hpp"

namespace boomgov::cli {

inline void write_files(const std::filesystem::path& directory,
                        const std::vector<std::pair<std::string, std::string>>& files) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw InputError(directory.string() + ": cannot create the output directory: " + ec.message());
  for (const auto& [name, content] : files) {
    std::string error;
    if (!report::write_file_atomically((directory / name).string(), content, error))
      throw InputError((directory / name).string() + ": " + error);
  }
}

}  // namespace boomgov::cli
