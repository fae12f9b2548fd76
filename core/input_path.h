#pragma once
/// @file
/// @brief The check every reader makes before it opens an input file.
#include <filesystem>
#include <string>

namespace toponav {

/// @brief Refuses an input that exists but is not a regular file (symbolic links followed): a
/// folder ("<path>: is a folder, not a <what>"), and a FIFO, device or socket, which would block
/// the open or never end ("<path>: is a FIFO, not a <what>; toponav reads only regular files").
/// It also refuses an input that is an output of the running command (OutputClaims,
/// core/output_path.h). A missing path passes: each reader says "cannot open" its own way.
/// @param what the kind of file the reader expects, with its article dropped ("JSON file")
/// @throws Error "<path>: <problem>"
void check_input_file(const std::filesystem::path& path, const std::string& what);

/// @brief Why an input could not be opened for reading, for the reader's one-line error: the
/// system's words ("No such file or directory", "Permission denied") for the path, asked anew
/// with access(2) after the stream's open failed (streams do not keep errno); "it could not be
/// opened" when the path has become readable since.
std::string open_failure(const std::filesystem::path& path);

}  // namespace toponav
