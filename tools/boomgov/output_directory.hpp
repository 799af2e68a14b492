#pragma once
// Writing a command's result files: all content is produced first, then each file is written
// atomically (to a temporary name, then renamed), so an error never leaves a partial file.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/report/plot.hpp"

namespace boomgov::cli {

// Files are given relative to `directory` (or absolute).
inline void write_files(const std::filesystem::path& directory,
                        const std::vector<std::pair<std::string, std::string>>& files) {
  for (const auto& [name, content] : files) {
    const std::filesystem::path path = directory / name;
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw InputError(path.parent_path().string() + ": cannot create the output directory: " + ec.message());
    std::string error;
    if (!report::write_file_atomically(path.string(), content, error)) throw InputError(path.string() + ": " + error);
  }
}

}  // namespace boomgov::cli
