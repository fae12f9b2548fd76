#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <mutex>
#include <random>
#include <regex>
#include <system_error>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/output_path.h"

namespace toponav {
namespace fs = std::filesystem;

namespace {

/// errno as text, read at once (any later call may change it); "" when nothing was set.
std::string errno_text(int err) { return err ? std::generic_category().message(err) : std::string(); }

std::string with_reason(const std::string& problem, const std::string& why) {
  return why.empty() ? problem : problem + ": " + why;
}

fs::path folder_of(const fs::path& target) {
  const fs::path parent = target.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

/// ".<name>.tmp-<16 hex><suffix>" beside `target`: hidden, recognisable by is_temp_name, and
/// unique across concurrent processes (<name> cut short when the whole would pass 255 bytes).
fs::path temp_name_beside(const fs::path& target, const std::string& suffix) {
  static thread_local std::mt19937_64 rng{(static_cast<uint64_t>(std::random_device{}()) << 32) ^
                                          std::random_device{}() ^ static_cast<uint64_t>(::getpid())};
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(rng()));
  // a target name near the 255-byte limit of a file name (legal) must still get a temp name: the
  // part of it the temp name repeats is cut, the random hex keeps it unique
  constexpr size_t kNameMax = 255;
  const size_t extra = 1 + 5 + 16 + suffix.size();
  std::string base = target.filename().string();
  if (base.size() + extra > kNameMax) base.resize(kNameMax > extra + 1 ? kNameMax - extra : 1);
  std::string name = ".";
  name += base;
  name += ".tmp-";
  name += hex;
  name += suffix;
  return folder_of(target) / name;
}

void create_folder_of(const fs::path& target) {
  std::error_code ec;
  fs::create_directories(folder_of(target), ec);
  if (ec) throw Error(target.string(), with_reason("cannot create its folder " + folder_of(target).string(), ec.message()));
}

/// fsync of a file or folder (a folder's entry for a renamed file is only durable after this).
void sync_path(const fs::path& p, const fs::path& target) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw Error(target.string(), with_reason("cannot sync " + p.string(), errno_text(err)));
  }
  ::close(fd);
}

void remove_quietly(const fs::path& p) {
  std::error_code ignored;
  fs::remove_all(p, ignored);
  forget_temp_path(p);
}

}  // namespace

bool is_temp_name(const std::string& name) {
  // Exactly the shapes this build makes — temp_name_beside's ".<name>.tmp-<16 hex>[.<extension>]" and
  // an output's lock ".<name>.tmp-lock" (core/output_path.h) — so a user's ".tmp/", ".notes.tmp",
  // ".notes.tmp1" or ".photos.tmp-2023/" is never taken for ours (and deleted with an output it lies
  // in). Older builds' leftovers (".<name>.tmp<digits>", ".<name>.tmp-<pid>") are not recognised:
  // an output holding one is refused, naming it, rather than a user's file of that shape lost.
  static const std::regex shape(R"(\..+\.tmp(-lock|-[0-9a-f]{16}(\.[A-Za-z0-9]{1,8})?))");
  return std::regex_match(name, shape);
}

fs::path make_temp_file_beside(const fs::path& target_in, const std::string& suffix) {
  const fs::path target = without_trailing_slash(target_in);
  create_folder_of(target);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path tmp = temp_name_beside(target, suffix);
    // O_EXCL: the name is ours alone; 0666 & umask as std::ofstream would create it.
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      register_temp_path(tmp);  // removed should a signal end the process before it is committed
      return tmp;
    }
    const int err = errno;
    if (err != EEXIST) throw Error(target.string(), with_reason("cannot create a temp file in " + folder_of(target).string(), errno_text(err)));
  }
  throw Error(target.string(), "cannot find a free temp file name in " + folder_of(target).string());
}

fs::path make_temp_dir_beside(const fs::path& target_in) {
  const fs::path target = without_trailing_slash(target_in);
  create_folder_of(target);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path tmp = temp_name_beside(target, "");
    std::error_code ec;
    if (fs::create_directory(tmp, ec)) {
      register_temp_path(tmp);
      return tmp;
    }
    if (ec) throw Error(target.string(), with_reason("cannot create a staging folder in " + folder_of(target).string(), ec.message()));
  }
  throw Error(target.string(), "cannot find a free staging folder name in " + folder_of(target).string());
}

void commit_file(const fs::path& tmp, const fs::path& target_in) {
  const fs::path target = through_link(target_in);
  if (const std::string kind = special_file_kind(target); !kind.empty()) {
    remove_quietly(tmp);
    throw Error(target.string(), "is " + kind + ", not a regular file; toponav does not write over it");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (!ec) {
    forget_temp_path(tmp);
    return;
  }
  const std::string why = ec.message();  // before remove_quietly, which may reset errno
  remove_quietly(tmp);
  throw Error(target.string(), with_reason("cannot move the written file into place", why));
}

void append_file_atomically(const fs::path& path_in, std::string_view text) {
  const fs::path path = through_link(without_trailing_slash(path_in));
  std::string bytes;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!fs::is_regular_file(path, ec)) throw Error(path.string(), "is not a regular file; toponav appends only to files");
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
    if (!in && !in.eof()) throw Error(path.string(), "cannot read it to append");
  }
  bytes += text;
  write_file_atomically(path, bytes);
}

void write_stream_atomically(const fs::path& path_in, const std::function<void(std::ostream&)>& write, bool durable) {
  const fs::path path = through_link(without_trailing_slash(path_in));
  if (fs::is_directory(path)) throw Error(path.string(), "is a folder, not a file");
  if (const std::string kind = special_file_kind(path); !kind.empty())
    throw Error(path.string(), "is " + kind + ", not a regular file; toponav does not write over it");
  const fs::path tmp = make_temp_file_beside(path);
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path.string(), with_reason("cannot open " + tmp.filename().string(), errno_text(errno)));
    write(out);
    out.close();  // a full disk often shows only here
    if (!out) throw Error(path.string(), with_reason("cannot write", errno_text(errno)));
    if (durable) sync_path(tmp, path);
  } catch (...) {
    remove_quietly(tmp);
    throw;
  }
  commit_file(tmp, path);
  if (durable) sync_path(folder_of(path), path);
}

void write_file_atomically(const fs::path& path, std::string_view bytes, bool durable) {
  write_stream_atomically(
      path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); }, durable);
}

void replace_atomically(const fs::path& source, const fs::path& target_in) {
  const fs::path target = through_link(without_trailing_slash(target_in));
  if (const std::string kind = special_file_kind(target); !kind.empty())
    throw Error(target.string(), "is " + kind + "; toponav puts its output only in the place of its own files and folders");
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target))) {
    fs::rename(source, target, ec);
    if (!ec) {
      forget_temp_path(source);
      return;
    }
    // Another process may have made `target` meanwhile: then replace it like an old output.
    if (ec != std::errc::file_exists && ec != std::errc::directory_not_empty)
      throw Error(target.string(), with_reason("cannot move the new output into place", ec.message()));
  }
  // One step where the filesystem can: the new output takes the old one's place and the old one
  // lands at `source`'s name, to be removed.
  if (::renameat2(AT_FDCWD, source.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    remove_quietly(source);
    return;
  }
  const int err = errno;
  if (err != EINVAL && err != ENOSYS && err != ENOTSUP)
    throw Error(target.string(), with_reason("cannot replace the old output", errno_text(err)));
  // Two steps: the old output aside, the new one in, and the old one back should that fail.
  const fs::path old = temp_name_beside(target, ".old");
  fs::rename(target, old, ec);
  if (ec) throw Error(target.string(), with_reason("cannot move the old output aside", ec.message()));
  fs::rename(source, target, ec);
  if (ec) {
    const std::string why = ec.message();
    std::error_code ignored;
    fs::rename(old, target, ignored);
    throw Error(target.string(), with_reason("cannot move the new output into place", why));
  }
  forget_temp_path(source);
  // only now may a signal's cleanup take the old output (before, it was the only one there is)
  register_temp_path(old);
  remove_quietly(old);
}

namespace {
struct StagingNames {
  std::mutex lock;
  std::vector<std::pair<std::string, std::string>> staging_to_final;  // never shrinks: one per staging folder made
};
StagingNames& staging_names() {
  static StagingNames n;
  return n;
}
}  // namespace

StagingDir::StagingDir(const fs::path& final_dir)
    : final_(through_link(without_trailing_slash(final_dir))), path_(make_temp_dir_beside(final_)) {
  try {
    lock_claimed_output(final_);  // an output whose folder was only made now (core/output_path.h)
  } catch (...) {
    remove_quietly(path_);
    throw;
  }
  StagingNames& n = staging_names();
  const std::lock_guard<std::mutex> hold(n.lock);
  n.staging_to_final.emplace_back(path_.string(), without_trailing_slash(final_dir).string());
}

std::string with_final_paths(std::string message) {
  StagingNames& n = staging_names();
  const std::lock_guard<std::mutex> hold(n.lock);
  // newest first: a staging folder made inside another (gen's per building) is named by its own
  // final path before the outer one is
  for (auto it = n.staging_to_final.rbegin(); it != n.staging_to_final.rend(); ++it) {
    const auto& [staging, final_path] = *it;
    for (size_t at = message.find(staging); at != std::string::npos; at = message.find(staging, at + final_path.size()))
      message.replace(at, staging.size(), final_path);
  }
  return message;
}

StagingDir::~StagingDir() {
  if (!committed_) remove_quietly(path_);
}

void StagingDir::commit() {
  replace_atomically(path_, final_);
  committed_ = true;
}

}  // namespace toponav
