#include "core/output_path.h"

#include <fnmatch.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <string_view>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"

namespace toponav {
namespace fs = std::filesystem;

namespace {

constexpr size_t kNamesShown = 5;  //!< foreign entries named in the refusal; the rest counted

/// A name against a shell pattern (fnmatch: *, ?, [0-9]); a wildcard never matches a hidden name.
bool matches(const std::string& pattern, const std::string& name) {
  return ::fnmatch(pattern.c_str(), name.c_str(), FNM_PERIOD) == 0;
}

/// The folder `out` goes into, or its nearest existing ancestor when that folder is still to be
/// made, must be a folder toponav may write in.
void check_writable_parent(const fs::path& out) {
  fs::path p = out.parent_path();
  for (;;) {
    if (p.empty()) p = ".";
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st)) throw Error(out.string(), p.string() + " is a file, not a folder");
      if (::access(p.c_str(), W_OK | X_OK) != 0) {
        const int err = errno;
        throw Error(out.string(), "cannot write in " + p.string() + " (" + std::generic_category().message(err) + ")");
      }
      return;
    }
    if (p == ".") throw Error(out.string(), "the current folder is gone");
    p = p.parent_path();
  }
}

/// "gpm/, oracle/" — sorted, the first few named and the rest counted.
std::string listing(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  std::string s;
  for (size_t i = 0; i < names.size() && i < kNamesShown; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > kNamesShown) s += ", and " + std::to_string(names.size() - kNamesShown) + " more";
  return s;
}

}  // namespace

std::string special_file_kind(const fs::path& path) {
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(path, ec);
  if (ec || !fs::exists(link)) return "";
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_symlink(link) && (ec || !fs::exists(st))) return "a symbolic link to nothing";
  if (fs::is_regular_file(st) || fs::is_directory(st)) return "";
  if (fs::is_block_file(st) || fs::is_character_file(st)) return "a device";
  if (fs::is_fifo(st)) return "a FIFO";
  if (fs::is_socket(st)) return "a socket";
  return "not a regular file";
}

fs::path through_link(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_symlink(fs::symlink_status(path, ec))) return path;
  const fs::path real = fs::canonical(path, ec);
  return ec ? path : real;
}

namespace {
void refuse_special(const fs::path& path, const char* what) {
  const std::string kind = special_file_kind(path);
  if (!kind.empty())
    throw Error(path.string(), "is " + kind + ", not a " + what + "; toponav writes only regular files and folders, so give another path");
}
}  // namespace

fs::path without_trailing_slash(const fs::path& path) {
  std::string s = path.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

bool layout_covers(const OutputLayout& layout, const fs::path& entry) {
  const std::string name = entry.filename().string();
  std::error_code ec;
  const bool folder = fs::is_directory(entry, ec);
  for (const OutputEntry& e : layout) {
    if (e.folder != folder || !matches(e.name, name)) continue;
    if (e.folder && !e.holds.empty() && !fs::exists(entry / e.holds, ec)) continue;
    return true;
  }
  return false;
}

fs::path check_output_folder(const fs::path& out, const OutputLayout& layout, bool force) {
  const fs::path dir = without_trailing_slash(out);
  if (dir.empty()) throw Error("--out", "is empty");
  const std::string name = dir.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw Error(out.string(), "names no folder of its own; give the output folder a name");
  refuse_special(dir, "folder");
  if (fs::is_symlink(fs::symlink_status(dir))) return check_output_folder(through_link(dir), layout, force);
  check_writable_parent(dir);
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return dir;
  if (!fs::is_directory(st)) {
    if (force) return dir;
    throw Error(dir.string(), "exists and is a file, not a folder; choose another --out or pass --force");
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    const int err = errno;
    throw Error(dir.string(), "cannot write in it (" + std::generic_category().message(err) + ")");
  }
  std::vector<std::string> foreign;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (is_temp_name(n) || layout_covers(layout, e.path())) continue;
    foreign.push_back(n + (e.is_directory(ec) ? "/" : ""));
  }
  if (ec) throw Error(dir.string(), "cannot list it (" + ec.message() + ")");
  if (foreign.empty() || force) return dir;
  throw Error(dir.string(), "exists and holds files toponav did not write (" + listing(foreign) +
                                "); choose another --out or pass --force");
}

bool looks_like(const fs::path& path, OutputKind kind) {
  std::ifstream in(path, std::ios::binary);
  char buf[64] = {};
  in.read(buf, sizeof buf);
  const std::string head(buf, static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  const size_t text = head.find_first_not_of(" \t\r\n");
  const auto starts = [&](std::string_view p) { return text != std::string::npos && head.compare(text, p.size(), p) == 0; };
  switch (kind) {
    case OutputKind::kPng: return head.rfind("\x89PNG\r\n\x1a\n", 0) == 0;
    case OutputKind::kJson: return starts("{") || starts("[");
    case OutputKind::kMp4: return head.size() >= 8 && head.compare(4, 4, "ftyp") == 0;
    case OutputKind::kDot: return starts("graph") || starts("digraph") || starts("strict");
    case OutputKind::kWeights: return head.rfind("TOPONAVW", 0) == 0;  // models/weights_io.h
  }
  return false;
}

void check_output_file(const fs::path& out, OutputKind kind) {
  const std::string s = out.string();
  if (s.empty()) throw Error("--out", "is empty");
  if (s.back() == '/') throw Error(s, "ends in '/' but names a file; drop the slash");
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw Error(s, "is a folder; a file goes here, so name the file");
  refuse_special(out, "regular file");
  check_writable_parent(through_link(out));
  static const char* const kNames[] = {"PNG image", "JSON file", "MP4 video", "DOT graph", "toponav weight file"};
  // an empty file holds nothing to lose (e.g. one made by mktemp for the output)
  if (fs::is_regular_file(out, ec) && fs::file_size(out, ec) > 0 && !ec && !looks_like(out, kind))
    throw Error(s, std::string("exists and is not a ") + kNames[static_cast<int>(kind)] +
                       ", so toponav did not write it; remove it or choose another path");
}

}  // namespace toponav
