#include "boomgov/runtime/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "boomgov/runtime/content_hash.hpp"

namespace boomgov {
namespace {

namespace fs = std::filesystem;

std::string reason(int err) { return std::strerror(err); }

std::string size_text(double bytes) {
  char buf[64];
  if (bytes >= 1024.0 * 1024.0 * 1024.0) std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  else if (bytes >= 1024.0 * 1024.0) std::snprintf(buf, sizeof buf, "%.1f MiB", bytes / (1024.0 * 1024.0));
  else std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
  return buf;
}

// Test builds only (tests/CMakeLists.txt compiles this file with BOOMGOV_TEST_HOOKS): a delay
// before each rename, so that a test can kill the writer between two of them.
void test_delay() {
#ifdef BOOMGOV_TEST_HOOKS
  if (const char* ms = std::getenv("BOOMGOV_TEST_WRITE_DELAY_MS")) ::usleep(static_cast<useconds_t>(std::atoi(ms)) * 1000U);
#endif
}

// The permissions a plain open(2) would give under the process's umask.
mode_t created_mode(mode_t requested) {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(requested & ~mask);
}

bool write_all(int fd, std::string_view content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// fsync of a directory, so that a rename in it survives a power cut.
bool sync_directory(const fs::path& directory) {
  const int fd = ::open(directory.empty() ? "." : directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0 || errno == EINVAL;  // some file systems cannot sync a directory
  ::close(fd);
  return ok;
}

fs::path parent_of(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

bool make_parents(const fs::path& path, std::string& error) {
  if (!path.has_parent_path()) return true;
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) error = path.string() + ": cannot create its directory " + path.parent_path().string() + ": " + ec.message();
  return !ec;
}

// `content` into the open `fd`, fsync'd and closed; false leaves errno.
bool fill(int fd, std::string_view content) {
  const bool ok = write_all(fd, content) && ::fsync(fd) == 0;
  const int err = errno;
  const bool closed = ::close(fd) == 0;
  errno = ok ? errno : err;
  return ok && closed;
}

// A fresh temporary beside `target` holding `content`: its path, or empty and `error`.
std::string stage(const fs::path& target, std::string_view content, std::string& error) {
  if (target.empty() || target.filename().empty()) {
    error = "'" + target.string() + "': not a file name";
    return "";
  }
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    error = target.string() + ": cannot write the file: it is a directory";
    return "";
  }
  if (!make_parents(target, error)) return "";
  std::string name = (parent_of(target) / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(name.data());  // O_CREAT | O_EXCL: a new file, never a planted link
  if (fd < 0) {
    error = target.string() + ": cannot write the file: " + reason(errno);
    return "";
  }
  ::fchmod(fd, created_mode(0666));  // mkstemp made it 0600
  if (!fill(fd, content)) {
    error = target.string() + ": cannot write the file: " + reason(errno);
    ::unlink(name.c_str());
    return "";
  }
  return name;
}

bool commit(const std::string& temporary, const fs::path& target, std::string& error) {
  test_delay();
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    error = target.string() + ": cannot write the file: " + reason(errno);
    ::unlink(temporary.c_str());
    return false;
  }
  if (!sync_directory(parent_of(target))) {
    error = target.string() + ": written, but its directory could not be synced: " + reason(errno);
    return false;
  }
  return true;
}

std::string manifest_json(const std::vector<std::pair<std::string, std::string>>& files) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [name, content] : files)
    list.push_back({{"name", name}, {"bytes", content.size()}, {"content_hash", content_hash(content)}});
  nlohmann::json j;
  j["format"] = kManifestFormat;
  j["files"] = list;
  return j.dump(2) + "\n";
}

bool is_manifest(const nlohmann::json& j) {
  return j.is_object() && j.contains("format") && j["format"] == kManifestFormat && j.contains("files") && j["files"].is_array();
}

bool has_manifest(const fs::path& directory) {
  std::string text, ignored;
  if (!read_regular_file((directory / kManifestName).string(), "manifest", kMebibyte, text, ignored)) return false;
  return is_manifest(nlohmann::json::parse(text, nullptr, false));
}

// Empty when boomgov may replace `directory` by a set of `names`; else why not.
std::string why_not_replaceable(const fs::path& directory, const std::set<std::string>& names) {
  if (has_manifest(directory)) return "";
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(directory, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file(ec) || e.is_symlink(ec) || names.count(name) == 0)
      return directory.string() + ": the directory holds '" + name +
             "', which boomgov did not write: give a new or empty output directory";
  }
  if (ec) return directory.string() + ": cannot list the directory: " + ec.message();
  return "";
}

// A new file `name` in the directory `dir_fd`.
bool write_new_file(const fs::path& directory, const std::string& name, std::string_view content, std::string& error) {
  const fs::path path = directory / name;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0 || !fill(fd, content)) {
    error = reason(errno);
    return false;
  }
  return true;
}

}  // namespace

bool read_regular_file(const std::string& path, const std::string& what, std::size_t max_bytes, std::string& content,
                       std::string& error) {
  content.clear();
  if (path.empty()) {
    error = "'': no " + what + " named (an empty path)";
    return false;
  }
  // O_NONBLOCK: opening a FIFO returns at once instead of waiting for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    error = path + ": cannot open the " + what + ": " + reason(errno);
    return false;
  }
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0;
  if (!ok) error = path + ": cannot read the " + what + ": " + reason(errno);
  else if (S_ISDIR(st.st_mode)) error = path + ": is a directory, not a " + what, ok = false;
  else if (!S_ISREG(st.st_mode)) error = path + ": is not a regular file (a pipe, device or socket), not read as the " + what, ok = false;
  else if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    error = path + ": the " + what + " holds " + size_text(static_cast<double>(st.st_size)) + ", more than the " +
            size_text(static_cast<double>(max_bytes)) + " a " + what + " may",
    ok = false;
  if (ok) {
    content.resize(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    // Read to the end (the file may have grown since fstat), never past the cap.
    while (ok) {
      if (done == content.size()) {
        if (content.size() > max_bytes) break;
        content.resize(std::min(max_bytes + 1, std::max<std::size_t>(2 * content.size(), 4096)));
      }
      const ssize_t n = ::read(fd, content.data() + done, content.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) error = path + ": cannot read the " + what + ": " + reason(errno), ok = false;
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    content.resize(done);
    if (ok && done > max_bytes)
      error = path + ": the " + what + " holds more than the " + size_text(static_cast<double>(max_bytes)) + " a " + what + " may",
      ok = false;
  }
  ::close(fd);
  if (!ok) content.clear();
  return ok;
}

bool write_file_atomically(const std::string& path, std::string_view content, std::string& error) {
  error.clear();
  const std::string temporary = stage(path, content, error);
  return !temporary.empty() && commit(temporary, path, error);
}

bool write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files, std::string& error) {
  error.clear();
  std::vector<std::string> staged;
  auto discard = [&staged] {
    for (const std::string& t : staged) ::unlink(t.c_str());
  };
  for (const auto& [path, content] : files) {
    staged.push_back(stage(path, content, error));
    if (staged.back().empty()) {
      staged.pop_back();
      discard();
      return false;
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i)
    if (!commit(staged[i], files[i].first, error)) {
      staged.erase(staged.begin(), staged.begin() + static_cast<long>(i) + 1);
      discard();
      return false;
    }
  return true;
}

bool write_directory_atomically(const std::string& directory_text, const std::vector<std::pair<std::string, std::string>>& files,
                                std::string& error) {
  error.clear();
  if (directory_text.empty()) {
    error = "'': not a directory name (an empty path)";
    return false;
  }
  std::string text = directory_text;
  while (text.size() > 1 && text.back() == '/') text.pop_back();  // "run/" is "run"
  fs::path directory(text);
  std::error_code ec;
  // A link to a directory: the set replaces the directory it points to, the link stays.
  if (fs::is_symlink(directory, ec) && fs::is_directory(directory, ec)) directory = fs::canonical(directory, ec);
  if (directory.filename() == "." || directory.filename() == "..")
    directory = fs::weakly_canonical(fs::absolute(directory, ec), ec);
  std::set<std::string> names{kManifestName};
  for (const auto& [name, content] : files) {
    if (name.empty() || name.find('/') != std::string::npos || name == kManifestName) {
      error = directory.string() + ": '" + name + "': not a plain file name of the set";
      return false;
    }
    names.insert(name);
  }
  const bool exists = fs::exists(fs::symlink_status(directory, ec));
  if (exists && !fs::is_directory(directory, ec)) {
    error = directory.string() + ": exists and is not a directory";
    return false;
  }
  if (exists) {
    error = why_not_replaceable(directory, names);
    if (!error.empty()) return false;
  }
  if (!make_parents(directory, error)) return false;
  const fs::path parent = parent_of(directory);
  std::string temporary = (parent / ("." + directory.filename().string() + ".XXXXXX")).string();
  if (::mkdtemp(temporary.data()) == nullptr) {
    error = directory.string() + ": cannot write the directory: " + reason(errno);
    return false;
  }
  auto discard = [&temporary] {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
  };
  for (const auto& [name, content] : files) {
    std::string problem;
    if (!write_new_file(temporary, name, content, problem)) {
      error = (directory / name).string() + ": cannot write the file: " + problem;
      discard();
      return false;
    }
  }
  std::string problem;
  if (!write_new_file(temporary, kManifestName, manifest_json(files), problem) || !sync_directory(temporary)) {
    error = (directory / kManifestName).string() + ": cannot write the file: " + (problem.empty() ? reason(errno) : problem);
    discard();
    return false;
  }
  ::chmod(temporary.c_str(), created_mode(0777));  // mkdtemp made it 0700
  test_delay();
  // One rename swaps the old set for the new; the old one is then at `temporary`.
  int done = ::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, directory.c_str(), exists ? RENAME_EXCHANGE : RENAME_NOREPLACE);
  if (done != 0 && errno == EEXIST && !exists) {  // another writer created it meanwhile
    error = why_not_replaceable(directory, names);
    if (!error.empty()) return discard(), false;
    done = ::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, directory.c_str(), RENAME_EXCHANGE);
  }
  if (done != 0 && (errno == EINVAL || errno == ENOSYS)) {
    // A file system without renameat2: move the old set aside, then the new one in; a crash
    // between the two leaves no directory (and the old set beside it), never a mixed one.
    std::string aside = (parent / ("." + directory.filename().string() + ".old.XXXXXX")).string();
    done = ::mkdtemp(aside.data()) == nullptr ? -1 : 0;
    if (done == 0) ::rmdir(aside.c_str());
    if (done == 0 && exists) done = ::rename(directory.c_str(), aside.c_str());
    if (done == 0) done = ::rename(temporary.c_str(), directory.c_str());
    if (done == 0 && exists) temporary = aside;
  }
  if (done != 0) {
    error = directory.string() + ": cannot write the directory: " + reason(errno);
    discard();
    return false;
  }
  discard();  // the old set, or nothing
  if (!sync_directory(parent)) {
    error = directory.string() + ": written, but its parent directory could not be synced: " + reason(errno);
    return false;
  }
  return true;
}

std::string manifest_mismatch(const std::string& directory, const std::string& name, std::string_view content) {
  const fs::path path = fs::path(directory) / kManifestName;
  std::string text, error;
  std::error_code ec;
  if (!fs::exists(path, ec)) return "";
  if (!read_regular_file(path.string(), "manifest", kMebibyte, text, error)) return error;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!is_manifest(j))
    return path.string() + ": not a " + std::string(kManifestFormat) + " manifest";
  for (const nlohmann::json& f : j["files"]) {
    if (!f.is_object() || !f.contains("name") || f["name"] != name) continue;
    if (f.contains("bytes") && f["bytes"] == content.size() && f.contains("content_hash") && f["content_hash"] == content_hash(content))
      return "";
    return path.string() + ": " + name + ": does not match the manifest of its set (a file from another run?)";
  }
  return path.string() + ": " + name + ": not listed in the manifest of its set (a file from another run?)";
}

}  // namespace boomgov
