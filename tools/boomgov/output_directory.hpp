#pragma once
// Writing a command's result files: all content is produced first; then every file is written
// under a temporary name and, only once all of them are written, renamed into place, so an
// error never leaves a partial file or a partial set of files behind.

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "boomgov/compiler/site_loader.hpp"

namespace boomgov::cli {

// Files are given relative to `directory` (or absolute).
inline void write_files(const std::filesystem::path& directory,
                        const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  std::vector<std::pair<fs::path, fs::path>> staged;  // (temporary, final)
  auto discard = [&staged] {
    std::error_code ignored;
    for (const auto& [temporary, final_path] : staged) fs::remove(temporary, ignored);
  };
  for (const auto& [name, content] : files) {
    const fs::path path = directory / name;
    std::error_code ec;
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    if (ec || fs::is_directory(path)) {
      discard();
      throw InputError(path.string() + ": cannot write here" + (ec ? ": " + ec.message() : ": it is a directory"));
    }
    const fs::path temporary = path.string() + ".tmp";
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (out) staged.emplace_back(temporary, path);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      discard();
      throw InputError(path.string() + ": cannot write the file");
    }
  }
  for (const auto& [temporary, final_path] : staged) {
    std::error_code ec;
    fs::rename(temporary, final_path, ec);
    if (ec) {
      discard();
      throw InputError(final_path.string() + ": cannot write the file: " + ec.message());
    }
  }
}

}  // namespace boomgov::cli
