#pragma once
/// @file
/// @brief The project's one atomic writer: files and folders appear whole or not at all.
///
/// A file is written to a temp file beside its target (same folder, so the rename cannot cross
/// filesystems) and renamed into place; a folder is built in a staging folder beside it and
/// renamed into place, replacing toponav's own earlier output in one step. On any failure the
/// temp file or staging folder is removed and a one-line toponav::Error "<path>: <problem>" is
/// thrown. Temp names start with '.' and contain ".tmp-" (is_temp_name), so listers skip them.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace toponav {

/// @brief Whether `name` (a file name, no folder) is one of toponav's temp or staging names —
/// a leftover of an interrupted write, never output: ".NAME.tmp-<16 hex>[.ext]" or an output's lock
/// ".NAME.tmp-lock", exactly (a user's ".notes.tmp1" is not one).
bool is_temp_name(const std::string& name);

/// @brief Writes `bytes` to `path` through a temp file beside it and a rename, creating missing
/// parent folders. `path` is untouched on failure and no temp file is left behind.
/// @param durable also fsync the file and its folder before returning (survives a power cut)
/// @throws Error "<path>: <problem>"
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes, bool durable = false);

/// @brief `path`'s bytes (none when it does not exist) followed by `text`, written as
/// write_file_atomically does (through a symbolic link at `path`): an append that a failure or
/// an interrupt leaves undone rather than half done.
/// @throws Error "<path>: <problem>"
void append_file_atomically(const std::filesystem::path& path, std::string_view text);

/// @brief write_file_atomically for writers that stream: `write` fills the temp file's stream.
/// An exception from `write` (or a failed stream) removes the temp file and propagates.
void write_stream_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                             bool durable = false);

/// @brief A fresh, empty, exclusively created temp file beside `target` whose name ends in
/// `suffix` (for writers that pick a format by extension, e.g. ".mp4"). Creates the folder.
/// The caller writes it and calls commit_file, or removes it.
/// @throws Error naming `target`
std::filesystem::path make_temp_file_beside(const std::filesystem::path& target, const std::string& suffix = "");

/// @brief A fresh, empty, exclusively created temp folder beside `target` (parent folders
/// created). Prefer StagingDir, which also removes it on failure.
/// @throws Error naming `target`
std::filesystem::path make_temp_dir_beside(const std::filesystem::path& target);

/// @brief Renames a written temp file onto `target` (an existing file is replaced atomically).
/// On failure the temp file is removed. @throws Error "<target>: <problem>"
void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& target);

/// @brief Puts `source` (a folder, or file, beside `target`) in the place of `target`, which may
/// exist: swapped in one atomic step (renameat2 RENAME_EXCHANGE) where the filesystem can, else
/// by two renames; the old `target` is removed only after the new one is in place.
/// @throws Error "<target>: <problem>"; then `target` is as it was and `source` still exists
void replace_atomically(const std::filesystem::path& source, const std::filesystem::path& target);

/// @brief A staging folder for an output that is a folder: made beside the final folder (parent
/// folders created), filled by the caller, then commit()ted into place. Removed with everything
/// in it when destroyed uncommitted (a failure or an exception), so no half output stays behind.
class StagingDir {
 public:
  /// @throws Error naming `final_dir` when the staging folder cannot be made
  explicit StagingDir(const std::filesystem::path& final_dir);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  /// @brief The staging folder to write into.
  const std::filesystem::path& path() const { return path_; }
  /// @brief Moves the staging folder to the final path (replace_atomically). Call once.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path path_;
  bool committed_ = false;
};

/// @brief `message` with every staging folder this process made (StagingDir) named by the output it
/// stood for: an error deep inside a command — a full disk under one frame of `render --out DIR` —
/// names DIR/frame_0003.png, the path the user gave, not a hidden staging folder that is gone by the
/// time the message prints. main applies it to every error it prints.
std::string with_final_paths(std::string message);

}  // namespace toponav
