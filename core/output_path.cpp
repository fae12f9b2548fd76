#include "core/output_path.h"

#include <fcntl.h>
#include <fnmatch.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/hash.h"
#include "core/interrupt.h"

namespace toponav {
namespace fs = std::filesystem;

namespace {

constexpr size_t kNamesShown = 5;  //!< foreign entries named in the refusal; the rest counted

/// A name against a shell pattern (fnmatch: *, ?, [0-9], and extglob's +([0-9])); a wildcard
/// never matches a hidden name.
bool matches(const std::string& pattern, const std::string& name) {
  return ::fnmatch(pattern.c_str(), name.c_str(), FNM_PERIOD | FNM_EXTMATCH) == 0;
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
  if (fs::is_symlink(link) && ec == std::errc::too_many_symbolic_link_levels) return "a loop of symbolic links";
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

namespace {

/// The declaration in `layout` that the existing entry `path` answers to, or nullptr: its name,
/// file or folder, the file a folder must hold, and a file's bytes when its kind is checked (an
/// empty file holds nothing to lose).
const OutputEntry* declaration_of(const OutputLayout& layout, const fs::path& path, bool folder) {
  const std::string name = path.filename().string();
  std::error_code ec;
  for (const OutputEntry& e : layout) {
    if (e.folder != folder || !matches(e.name, name)) continue;
    if (e.folder && !e.holds.empty() && !fs::exists(path / e.holds, ec)) continue;
    if (!e.folder && e.checks_kind && fs::file_size(path, ec) > 0 && !ec && !not_written_by_toponav(path, e.kind).empty())
      continue;
    return &e;
  }
  return nullptr;
}

/// Appends the entries under `dir` that `layout` does not declare, recursively through the
/// folders it declares, as "prefix/name" ("traces/notes.txt", "runs/mine/").
void collect_foreign(const fs::path& dir, const OutputLayout& layout, const std::string& prefix,
                     std::vector<std::string>& foreign, std::error_code& ec) {
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (is_temp_name(n)) continue;
    std::error_code ignored;
    const bool folder = e.is_directory(ignored);
    const OutputEntry* d = declaration_of(layout, e.path(), folder);
    if (d == nullptr) {
      foreign.push_back(prefix + n + (folder ? "/" : ""));
    } else if (folder && d->checks_inside) {
      // a folder that cannot be listed cannot be shown to hold only toponav's files
      std::error_code sub;
      collect_foreign(e.path(), d->inside, prefix + n + "/", foreign, sub);
      if (sub) foreign.push_back(prefix + n + "/ (cannot list it: " + sub.message() + ")");
    }
  }
}

}  // namespace

bool layout_covers(const OutputLayout& layout, const fs::path& entry) {
  std::error_code ec;
  const bool folder = fs::is_directory(entry, ec);
  const OutputEntry* d = declaration_of(layout, entry, folder);
  if (d == nullptr) return false;
  if (!folder || !d->checks_inside) return true;
  std::vector<std::string> foreign;
  collect_foreign(entry, d->inside, "", foreign, ec);
  return foreign.empty() && !ec;
}

namespace {
/// "a/missing/../b" does not resolve (the kernel walks into `missing` first), but making the
/// output's folder would create `missing` and then write beside it: refused before anything is made.
void refuse_dot_dot_through_missing(const fs::path& out) {
  fs::path prefix;
  for (const fs::path& part : out) {
    if (part == ".." && !prefix.empty()) {
      std::error_code ec;
      if (!fs::is_directory(prefix, ec))
        throw Error(out.string(), "goes through " + prefix.string() + "/.., but " + prefix.string() +
                                      " is not an existing folder; give the path without it");
    }
    prefix /= part;
  }
}

fs::path check_folder(const fs::path& out, const OutputLayout& layout, bool force) {
  const fs::path dir = without_trailing_slash(out);
  if (dir.empty()) throw Error("--out", "is empty");
  refuse_dot_dot_through_missing(dir);
  const std::string name = dir.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw Error(out.string(), "names no folder of its own; give the output folder a name");
  refuse_special(dir, "folder");
  if (fs::is_symlink(fs::symlink_status(dir))) return check_folder(through_link(dir), layout, force);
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
  collect_foreign(dir, layout, "", foreign, ec);
  if (ec) throw Error(dir.string(), "cannot list it (" + ec.message() + ")");
  if (foreign.empty() || force) return dir;
  throw Error(dir.string(), "exists and holds files toponav did not write (" + listing(foreign) +
                                "); choose another --out or pass --force");
}
}  // namespace

namespace {

/// An output's lock, held from its check to the end of the command.
struct OutputLock {
  int fd;
  fs::path file;
};

/// The outputs checked while an OutputClaims scope is open (main's, around one command).
struct Claims {
  std::mutex mu;
  int scopes = 0;
  std::vector<fs::path> outputs;   //!< canonical
  std::vector<fs::path> readable;  //!< canonical: allow_reading_output
  std::vector<OutputLock> locks;
  std::vector<std::pair<fs::path, fs::path>> pending;  //!< (canonical, as given): claimed before their folder existed
  std::vector<OutputLock> read_locks;  //!< shared flocks on the folders of the files this command read
};

constexpr size_t kMaxReadLocks = 256;      //!< folders a command holds a reader's lock on (one descriptor each; fewer under a low `ulimit -n`)
constexpr size_t kMaxEntriesProbed = 200000;  //!< entries of an output folder looked through before it is replaced
Claims& claims() {
  static Claims c;
  return c;
}

fs::path canonical_of(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  if (ec) return p;
  const fs::path c = fs::weakly_canonical(a, ec);
  return ec ? a.lexically_normal() : c;
}

/// Whether `p` is `folder` or lies inside it (both canonical).
bool within(const fs::path& p, const fs::path& folder) {
  auto pi = p.begin();
  for (auto fi = folder.begin(); fi != folder.end(); ++fi, ++pi) {
    if (fi->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *fi) return false;
  }
  return true;
}

/// The lock file of an output: ".NAME.tmp-lock" beside it (a temp's name, so the cleanup of an
/// immediate exit removes it, and no building lister or folder check takes it for data).
fs::path lock_file_of(const fs::path& out) {
  // An output name near the 255-byte limit (legal) would give a lock name past it, which no
  // filesystem takes, and the output went unlocked: the name is cut, and the cut part's hash
  // keeps two long names that share their first bytes apart.
  constexpr size_t kNameMax = 255, kExtra = 1 + 9;  // ".", ".tmp-lock"
  std::string base = out.filename().string();
  if (base.size() + kExtra > kNameMax) {
    char hex[18];
    std::snprintf(hex, sizeof hex, "-%016llx", static_cast<unsigned long long>(fnv1a(base)));
    base.resize(kNameMax - kExtra - 17);
    base += hex;
  }
  std::string name = ".";  // appended piecewise: GCC 12 flags "literal" + string with -Wrestrict
  name += base;
  name += ".tmp-lock";
  return out.parent_path() / name;
}

/// Whether `name` has lock_file_of's shape (".NAME.tmp-lock").
bool is_lock_name(const std::string& name) { return name.size() > 10 && name[0] == '.' && name.ends_with(".tmp-lock"); }

/// The pid a lock file names ("?" when it holds none yet).
std::string holder_of(int fd) {
  char buf[24] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string pid(buf, n > 0 ? static_cast<size_t>(n) : 0);
  return pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos ? "?" : pid;
}

/// Opens a lock file, never through a link nor blocking on a FIFO: -1 when there is none (or it
/// is not a regular file). `create` makes it, or opens another user's for reading (flock needs no
/// write permission).
int open_lock_file(const fs::path& file, bool create) {
  constexpr int kSafe = O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK;
  int fd = ::open(file.c_str(), (create ? O_RDWR | O_CREAT : O_RDONLY) | kSafe, 0644);
  if (fd < 0 && create && errno == EACCES) fd = ::open(file.c_str(), O_RDONLY | kSafe);
  if (fd < 0) return -1;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// The pid of another process holding `file`'s lock, "" when none does. A filesystem without
/// flock (some network and FUSE mounts) holds no lock either: only EWOULDBLOCK means busy.
std::string busy_holder(const Claims& c, const fs::path& file) {
  if (std::any_of(c.locks.begin(), c.locks.end(), [&](const OutputLock& l) { return l.file == file; })) return "";
  const int fd = open_lock_file(file, false);
  if (fd < 0) return "";
  const bool busy = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  const std::string pid = busy ? holder_of(fd) : "";
  ::close(fd);
  return pid;
}

/// Refuses `path` (to read, or to write inside) while another toponav holds the lock of a folder
/// it lies in — or, `self` true, of `path` itself.
void refuse_inside_written(const Claims& c, const fs::path& path, const fs::path& shown, bool self, const std::string& doing) {
  for (fs::path p = self ? path : path.parent_path(); p.has_relative_path() && p.has_filename(); p = p.parent_path())
    if (const std::string pid = busy_holder(c, lock_file_of(p)); !pid.empty())
      throw Error(shown.string(), (p == path ? std::string("is") : "lies in " + p.string() + ", which is") +
                                      " being written by another toponav (pid " + pid + ") now; wait for that run to end" + doing);
}

void probe_readers_and_writers(const Claims& c, const fs::path& out, const fs::path& shown);

/// Takes `out`'s lock for the command (c.mu held): another toponav writing or about to write the
/// same path, or a folder it lies in, is refused, so two runs never interleave in one output.
/// flock is released by the kernel when a process dies however it dies, so a lock file left by a
/// killed run binds nothing. An output whose folder is still to be made is locked once it is
/// (StagingDir, lock_claimed_output).
void take_lock(Claims& c, const fs::path& out, const fs::path& shown) {
  const fs::path file = lock_file_of(out);
  for (const OutputLock& l : c.locks)
    if (l.file == file) return;  // claimed twice by this command
  for (const fs::path& part : out.parent_path())
    if (is_temp_name(part.string())) return;  // inside a staging folder: this process's alone
  refuse_inside_written(c, out, shown, false, ", or choose another output");
  std::error_code ec;
  if (!fs::is_directory(file.parent_path(), ec)) {
    c.pending.push_back({out, shown});
    return;
  }
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int fd = open_lock_file(file, true);
    if (fd < 0) return;  // a folder this user cannot write in: the command's own write says so
    if (struct stat st {}; ::fstat(fd, &st) != 0 || st.st_size > 20 || (st.st_size > 0 && holder_of(fd) == "?")) {
      ::close(fd);  // a file of that name toponav did not write (a lock holds a pid or nothing): left alone, no lock
      return;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const bool busy = errno == EWOULDBLOCK;
      const std::string pid = busy ? holder_of(fd) : "";
      ::close(fd);
      if (!busy) return;  // no flock on this filesystem: nothing to lock with
      throw Error(shown.string(), "another toponav (pid " + pid +
                                      ") is writing it now; wait for that run to end, or choose another output");
    }
    // the holder before us may have removed the file between our open and our lock: ours must be
    // the file at the path, or a third run would lock another one
    struct stat held {}, at_path {};
    if (::fstat(fd, &held) == 0 && ::lstat(file.c_str(), &at_path) == 0 && held.st_ino == at_path.st_ino &&
        held.st_dev == at_path.st_dev) {
      const std::string pid = std::to_string(::getpid());
      if (::ftruncate(fd, 0) == 0) [[maybe_unused]] const ssize_t w = ::pwrite(fd, pid.data(), pid.size(), 0);
      register_lock_path(file);
      c.locks.push_back({fd, file});
      // again now that this lock is held: a run replacing a folder above took its lock and probed
      // below it between the first check and this lock, and would not have seen this one
      refuse_inside_written(c, out, shown, false, ", or choose another output");
      if (fs::is_directory(out, ec) && !fs::is_symlink(out, ec)) probe_readers_and_writers(c, out, shown);
      return;
    }
    ::close(fd);
  }
}

/// The pid holding a flock on the file (device, inode) other than this process, from
/// /proc/locks; "" when none is listed there.
std::string flock_holder(const struct stat& st) {
  std::ifstream in("/proc/locks");
  char dev[64];
  std::snprintf(dev, sizeof dev, "%02x:%02x:%llu", ::major(st.st_dev), ::minor(st.st_dev),
                static_cast<unsigned long long>(st.st_ino));
  const std::string self = std::to_string(::getpid());
  for (std::string line; std::getline(in, line);) {
    if (line.find(" FLOCK ") == std::string::npos) continue;
    const size_t at = line.find(std::string(" ") + dev + " ");
    if (at == std::string::npos) continue;
    const size_t start = line.rfind(' ', at - 1);
    const std::string pid = line.substr(start + 1, at - start - 1);
    if (pid != self) return pid;
  }
  return "";
}

/// A reader's shared lock on the folder holding `input` (c.mu held): a run that later checks an
/// output this folder is in, or is, sees it and is refused (probe_readers_and_writers) instead of
/// replacing files the reader has still to read. Nothing when the folder cannot be opened, when
/// flock is not supported, or past kMaxReadLocks folders.
void share_folder(Claims& c, const fs::path& folder) {
  // one descriptor each, so at most an eighth of the process's limit (`ulimit -n 64`: 8), or the
  // locks themselves would make the reads they guard fail with "Too many open files"
  static const size_t limit = [] {
    struct rlimit rl {};
    if (::getrlimit(RLIMIT_NOFILE, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return kMaxReadLocks;
    return std::min(kMaxReadLocks, static_cast<size_t>(rl.rlim_cur / 8));
  }();
  if (c.read_locks.size() >= limit) return;
  for (const OutputLock& l : c.read_locks)
    if (l.file == folder) return;
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return;
  // a writer's probe holds LOCK_EX for an instant: wait that out rather than read unlocked (the
  // writer may yet refuse itself, and then its lock file would not refuse this read)
  for (int attempt = 0; ::flock(fd, LOCK_SH | LOCK_NB) != 0; ++attempt) {
    if (errno != EWOULDBLOCK || attempt == 50) {
      ::close(fd);  // no flock here, or held long: a writer's lock file refuses this read next
      return;
    }
    ::usleep(2000);
  }
  c.read_locks.push_back({fd, folder});
}

/// Before an existing output folder is replaced (c.mu held, its lock taken): refuses when another
/// toponav is reading in it (a shared lock on it or a folder below it) or writing an output below
/// it (a lock file below it held), so neither finds its files replaced half-way.
void probe_readers_and_writers(const Claims& c, const fs::path& out, const fs::path& shown) {
  const auto own_read = [&](const fs::path& p) {
    return std::any_of(c.read_locks.begin(), c.read_locks.end(), [&](const OutputLock& l) { return l.file == p; });
  };
  const auto probe_folder = [&](const fs::path& folder) {
    if (own_read(folder)) return;
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NONBLOCK | O_NOFOLLOW);
    if (fd < 0) return;
    const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    struct stat st {};
    const std::string pid = busy && ::fstat(fd, &st) == 0 ? flock_holder(st) : "";
    if (!busy) ::flock(fd, LOCK_UN);
    ::close(fd);
    if (busy)
      throw Error(shown.string(), "another toponav" + (pid.empty() ? std::string() : " (pid " + pid + ")") + " is reading " +
                                      (folder == out ? std::string("it") : folder.string()) +
                                      " now; wait for that run to end, or choose another output");
  };
  probe_folder(out);
  std::error_code ec;
  fs::recursive_directory_iterator it(out, fs::directory_options::skip_permission_denied, ec), end;
  for (size_t n = 0; !ec && it != end && n < kMaxEntriesProbed; it.increment(ec), ++n) {
    const fs::path p = it->path();
    const std::string name = p.filename().string();
    if (it->is_symlink(ec)) continue;
    if (it->is_directory(ec)) {
      probe_folder(p);
    } else if (is_lock_name(name)) {
      if (const std::string pid = busy_holder(c, p); !pid.empty())
        throw Error(shown.string(), "holds " + p.parent_path().string() + "/" + name.substr(1, name.size() - 10) +
                                        ", which another toponav (pid " + pid + ") is writing now; wait for that run to end, or choose another output");
    }
  }
}

void release_locks(Claims& c) {
  for (const OutputLock& l : c.locks) {
    forget_temp_path(l.file);  // first: a signal from here on leaves the file rather than remove another's
    ::unlink(l.file.c_str());  // before the lock goes: a run waiting on this file sees it gone and retries
    ::close(l.fd);
  }
  c.locks.clear();
  c.pending.clear();
  for (const OutputLock& l : c.read_locks) ::close(l.fd);
  c.read_locks.clear();
}

/// Refuses to read `input` while another toponav holds the lock of it or of a folder it lies in
/// (an eval replacing the results a render is about to read).
void refuse_reading_while_written(const Claims& c, const fs::path& input, const fs::path& shown) {
  refuse_inside_written(c, input, shown, true, "");
}

void claim(const fs::path& out) {
  Claims& c = claims();
  const std::lock_guard<std::mutex> lock(c.mu);
  if (c.scopes == 0) return;
  const fs::path canonical = canonical_of(out);
  c.outputs.push_back(canonical);
  take_lock(c, canonical, out);
}

}  // namespace

OutputClaims::OutputClaims() {
  const std::lock_guard<std::mutex> lock(claims().mu);
  ++claims().scopes;
}

OutputClaims::~OutputClaims() {
  const std::lock_guard<std::mutex> lock(claims().mu);
  if (--claims().scopes == 0) claims().outputs.clear(), claims().readable.clear(), release_locks(claims());
}

void lock_claimed_output(const fs::path& out) {
  Claims& c = claims();
  const std::lock_guard<std::mutex> lock(c.mu);
  if (c.scopes == 0 || c.pending.empty()) return;
  const fs::path canonical = canonical_of(out);
  for (size_t i = 0; i < c.pending.size(); ++i)
    if (c.pending[i].first == canonical) {
      const fs::path shown = c.pending[i].second;
      c.pending.erase(c.pending.begin() + static_cast<std::ptrdiff_t>(i));
      take_lock(c, canonical, shown);
      return;
    }
}

void allow_reading_output(const fs::path& out) {
  Claims& c = claims();
  const std::lock_guard<std::mutex> lock(c.mu);
  if (c.scopes > 0) c.readable.push_back(canonical_of(out));
}

void refuse_reading_an_output(const fs::path& input) {
  Claims& c = claims();
  const std::lock_guard<std::mutex> lock(c.mu);
  if (c.scopes == 0) return;
  const fs::path p = canonical_of(input);
  share_folder(c, p.parent_path());  // before the writers' locks are looked at: one of the two runs sees the other
  refuse_reading_while_written(c, p, input);
  for (const fs::path& r : c.readable)
    if (within(p, r)) return;
  for (const fs::path& o : c.outputs)
    if (within(p, o))
      throw Error(input.string(), p == o ? std::string("is also this command's output, which it replaces; give the output another path")
                                         : "lies inside this command's output " + o.string() +
                                               ", which it replaces; give the output another path");
}

void refuse_same_output(const std::vector<std::pair<std::string, fs::path>>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i)
    for (size_t j = i + 1; j < outputs.size(); ++j) {
      if (outputs[i].second.empty() || outputs[j].second.empty()) continue;
      const fs::path a = canonical_of(through_link(outputs[i].second)), b = canonical_of(through_link(outputs[j].second));
      if (within(a, b) || within(b, a))
        throw Error(outputs[j].second.string(), "is given as both " + outputs[i].first + " and " + outputs[j].first +
                                                    " (" + outputs[i].second.string() + "); each output needs a path of its own");
    }
}

fs::path check_output_folder(const fs::path& out, const OutputLayout& layout, bool force) {
  const fs::path dir = check_folder(out, layout, force);
  claim(dir);
  return dir;
}

fs::path check_output_root(const fs::path& out, const OutputLayout& layout, bool force) {
  return check_folder(out, layout, force);
}

namespace {

/// The chunk types of a PNG file, in order, as far as its chunk list can be followed.
std::vector<std::string> png_chunks(std::ifstream& in) {
  std::vector<std::string> types;
  in.seekg(8);
  for (unsigned char h[8]; types.size() < 100000 && in.read(reinterpret_cast<char*>(h), 8);) {
    const uint64_t len = (uint64_t{h[0]} << 24) | (uint64_t{h[1]} << 16) | (uint64_t{h[2]} << 8) | h[3];
    types.emplace_back(reinterpret_cast<const char*>(h + 4), 4);
    if (types.back() == "IEND") break;
    in.seekg(static_cast<std::streamoff>(len + 4), std::ios::cur);  // data and CRC
  }
  return types;
}

/// Whether the top-level 'moov' box of the MP4 `path` holds `text` (a box of at most 64 MB: the
/// index and metadata of a video, not its frames, which are in 'mdat').
bool moov_holds(const fs::path& path, std::string_view text) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const uint64_t length = fs::file_size(path, ec);
  if (ec) return false;
  uint64_t at = 0;
  for (int boxes = 0; at + 8 <= length && boxes < 4096; ++boxes) {
    unsigned char h[16];
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(h), 8)) return false;
    uint64_t size = (uint64_t{h[0]} << 24) | (uint64_t{h[1]} << 16) | (uint64_t{h[2]} << 8) | h[3];
    uint64_t header = 8;
    if (size == 1) {  // a 64-bit size follows the type
      if (!in.read(reinterpret_cast<char*>(h + 8), 8)) return false;
      size = 0;
      for (int i = 8; i < 16; ++i) size = (size << 8) | h[i];
      header = 16;
    } else if (size == 0) {
      size = length - at;  // the box runs to the end of the file
    }
    if (size < header || size > length - at) return false;
    if (std::memcmp(h + 4, "moov", 4) == 0) {
      if (size - header > (64u << 20)) return false;
      std::string body(static_cast<size_t>(size - header), '\0');
      if (!in.read(body.data(), static_cast<std::streamsize>(body.size()))) return false;
      return body.find(text) != std::string::npos;
    }
    at += size;
  }
  return false;
}

}  // namespace

std::string not_written_by_toponav(const fs::path& path, OutputKind kind) {
  std::ifstream in(path, std::ios::binary);
  char buf[64] = {};
  in.read(buf, sizeof buf);
  const std::string head(buf, static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  in.clear();
  const auto starts = [&](std::string_view p) { return head.compare(0, p.size(), p) == 0; };
  switch (kind) {
    case OutputKind::kPng: {
      if (!starts("\x89PNG\r\n\x1a\n")) return "is not a PNG image";
      // toponav's encoder (OpenCV's) writes the image chunks only; a photo or screenshot saved by
      // another program carries metadata (text, colour profile, resolution, EXIF)
      for (const std::string& t : png_chunks(in))
        if (t != "IHDR" && t != "IDAT" && t != "IEND")
          return "is a PNG image holding a '" + t + "' chunk, which toponav never writes";
      return "";
    }
    case OutputKind::kJson: {
      const size_t first = head.find_first_not_of(" \t\r\n");
      if (first == std::string::npos || (head[first] != '{' && head[first] != '[')) return "is not a JSON file";
      // toponav writes JSON indented by one space (two for eval-predictor, eval-mapping and the
      // perception reports): "{\n \"…", "[\n  {…", or an empty "[]" / "{}"
      const bool empty = head.size() >= 2 && (head[1] == ']' || head[1] == '}');
      const size_t indent = head.size() >= 2 && head[1] == '\n' ? head.find_first_not_of(' ', 2) - 2 : 0;
      const bool indented = (indent == 1 || indent == 2) && head.size() > 2 + indent && head[2 + indent] != '\n' &&
                            head[2 + indent] != '\t';
      if (first == 0 && (empty || indented)) return "";
      return "is a JSON file not laid out as toponav writes one (indents of one or two spaces)";
    }
    case OutputKind::kMp4: {
      if (head.size() < 8 || head.compare(4, 4, "ftyp") != 0) return "is not an MP4 video";
      if (moov_holds(path, kVideoComment)) return "";
      // toponav's videos before the comment: the 32-byte 'ftyp' box of FFmpeg 5.1's mp4 muxer (a
      // camera's or a phone's video names other brands: "mp42", "qt  ", "3gp4", …)
      static constexpr std::string_view kFtyp("\0\0\0\x20" "ftypisom\0\0\x02\0" "isomiso2avc1mp41", 32);
      if (head.size() < kFtyp.size() || std::string_view(head).substr(0, kFtyp.size()) != kFtyp)
        return "is an MP4 video that toponav's encoder did not write (no \"" + std::string(kVideoComment) + "\" comment)";
      return "";
    }
    case OutputKind::kDot:
      // the one DOT toponav writes: export --format dot's scene graph
      return starts("graph scene {\n") ? "" : "is not a DOT graph toponav writes (those begin 'graph scene {')";
    case OutputKind::kTrace:
      // engine::trace_json's one line of sorted keys: "agent" comes first
      return starts("{\"agent\":{") ? "" : "is not a trace toponav writes (those begin '{\"agent\":{')";
    case OutputKind::kWeights:
      return starts("TOPONAVW") ? "" : "is not a toponav weight file";  // models/weights_io.h
    case OutputKind::kMarkdown: {
      if (head.find('\0') != std::string::npos || starts("\x89PNG")) return "is not a text file (it holds binary bytes)";
      const size_t first = head.find_first_not_of(" \t\r\n");
      if (first != std::string::npos && (head[first] == '{' || head[first] == '['))
        return "is a JSON file, not Markdown to append to";
      return "";
    }
  }
  return "is not a file toponav writes";
}

void check_output_file(const fs::path& out, OutputKind kind) {
  const std::string s = out.string();
  if (s.empty()) throw Error("--out", "is empty");
  if (s.back() == '/') throw Error(s, "ends in '/' but names a file; drop the slash");
  refuse_dot_dot_through_missing(out);
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw Error(s, "is a folder; a file goes here, so name the file");
  refuse_special(out, "regular file");
  check_writable_parent(through_link(out));
  // an empty file holds nothing to lose (e.g. one made by mktemp for the output)
  if (fs::is_regular_file(out, ec) && fs::file_size(out, ec) > 0 && !ec)
    if (const std::string why = not_written_by_toponav(out, kind); !why.empty())
      throw Error(s, "exists and " + why + (kind == OutputKind::kMarkdown ? "; --append-md adds to Markdown text only"
                                                                        : ", so toponav did not write it; remove it or choose another path"));
  claim(through_link(out));
}

}  // namespace toponav
