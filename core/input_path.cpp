#include "core/input_path.h"

#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "core/error.h"
#include "core/output_path.h"

namespace toponav {
namespace fs = std::filesystem;

namespace {
std::string with_article(const std::string& what) {
  const bool vowel = !what.empty() && std::string("aeiouAEIOU").find(what[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + what;
}
}  // namespace

void check_input_file(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path.string(), "is a folder, not " + with_article(what));
  refuse_reading_an_output(path);
  const std::string kind = special_file_kind(path);
  if (kind.empty() || kind == "a symbolic link to nothing") return;  // missing: the reader's own "cannot open"
  throw Error(path.string(), "is " + kind + ", not " + with_article(what) + "; toponav reads only regular files");
}

std::string open_failure(const fs::path& path) {
  const int failed = errno;  // the failed open's own reason, when nothing has reset it since
  if (::access(path.c_str(), R_OK) != 0) return std::generic_category().message(errno);
  // readable: the file is fine, the process was not (out of descriptors or memory), or it changed since
  if (failed == EMFILE || failed == ENFILE || failed == ENOMEM) return std::generic_category().message(failed);
  return "it could not be opened";
}

}  // namespace toponav
