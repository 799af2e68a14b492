#pragma once
// Files in and out: the one reader and the one writer every boomgov command uses
// (docs/robustness.md, "Files").
// - Reading: regular files only, opened without blocking (a FIFO, a device or a directory is
//   refused at once, never waited on), no larger than a cap the caller names [bytes].
// - Writing one file: a fresh temporary beside the target (mkstemp: O_EXCL, so never through a
//   planted symlink nor shared with a concurrent writer), written, fsync'd, renamed over the
//   target, the directory fsync'd: the target holds the old content or the new, never a mix.
// - Writing a set of files as one directory: the set is written into a fresh sibling directory
//   with a manifest.json (names, sizes, content hashes), then swapped with the old directory in
//   one rename (RENAME_EXCHANGE): a reader sees the old set or the new one, never a mix.
// Every function returns false and one line "PATH: what failed: strerror" on failure.

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace boomgov {

inline constexpr std::size_t kMebibyte = std::size_t{1} << 20;
// Size caps of the files boomgov reads [bytes] (docs/robustness.md).
inline constexpr std::size_t kMaxSiteBytes = 64 * kMebibyte;
inline constexpr std::size_t kMaxArtifactBytes = 512 * kMebibyte;
inline constexpr std::size_t kMaxOctreeBytes = 512 * kMebibyte;
inline constexpr std::size_t kMaxTrajectoryBytes = 1024 * kMebibyte;
inline constexpr std::size_t kMaxPointCloudBytes = 1024 * kMebibyte;

// `what` names the file in messages ("site file"). A missing file, a non-regular one and one
// over `max_bytes` give distinct messages.
bool read_regular_file(const std::string& path, const std::string& what, std::size_t max_bytes, std::string& content,
                       std::string& error);

bool write_file_atomically(const std::string& path, std::string_view content, std::string& error);

// Several loose files (e.g. an artifact and its SVG, possibly in different directories): each
// is staged under its own temporary first, then all are renamed; a failure before the renames
// leaves every target as it was.
bool write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files, std::string& error);

// The name of the manifest a directory set carries, and its format.
inline constexpr const char* kManifestName = "manifest.json";
inline constexpr const char* kManifestFormat = "boomgov-output/1";

// Writes `files` (plain names, no '/') as the whole content of `directory`, plus the manifest.
// An existing `directory` is replaced only when boomgov wrote it (it holds a manifest, or only
// files of the names being written) or it is empty; otherwise it is refused, untouched.
bool write_directory_atomically(const std::string& directory, const std::vector<std::pair<std::string, std::string>>& files,
                                std::string& error);

// The manifest of `directory`, when it has one: checks that `name` is listed with the content
// given. Empty when consistent or when there is no manifest; else the problem, one line.
std::string manifest_mismatch(const std::string& directory, const std::string& name, std::string_view content);

}  // namespace boomgov
