#pragma once
/// @file
/// @brief "Outputs are the user's" (DESIGN.md): every --out is checked before any work starts.
///
/// A command declares the entries it writes into its output folder (an OutputLayout). An existing
/// folder is toponav's own earlier output iff every entry in it is one of those (leftover temp
/// names of an interrupted run count too); only then may the command replace it. No marker file
/// is written: the folder's contents are the evidence. `--out DIR/` means `--out DIR`.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace toponav {

/// @brief What a command writes at an output file path. An existing file there is replaced only
/// when it is laid out as toponav writes that kind (not_written_by_toponav): a user's notes,
/// photo, minified or four-space JSON or own graph given as --out by mistake are refused, not lost.
/// kMarkdown is a file appended to (--append-md): any text but JSON will do.
/// kTrace is an episode trace (compact JSON; inside results folders only).
enum class OutputKind { kPng, kJson, kMp4, kDot, kWeights, kMarkdown, kTrace };

/// @brief One kind of entry a command writes into its output folder, and for a folder what it
/// holds in turn: an existing entry counts as toponav's only when everything in it does too.
struct OutputEntry {
  OutputEntry(std::string name, bool folder = false, std::string holds = "")
      : name(std::move(name)), folder(folder), holds(std::move(holds)) {}
  /// A file whose bytes must also be laid out as toponav writes `kind` (not_written_by_toponav).
  static OutputEntry file(std::string name, OutputKind kind) {
    OutputEntry e(std::move(name));
    e.kind = kind, e.checks_kind = true;
    return e;
  }
  /// A folder holding only entries of `inside` (recursively); `holds` as below.
  static OutputEntry folder_of(std::string name, std::vector<OutputEntry> inside, std::string holds = "") {
    OutputEntry e(std::move(name), true, std::move(holds));
    e.inside = std::move(inside), e.checks_inside = true;
    return e;
  }

  std::string name;   //!< exact name, or a shell pattern with extglob ("frame_+([0-9]).png", "*")
  bool folder;        //!< a folder (shown with a trailing '/') rather than a file
  std::string holds;  //!< folders only: a file it must hold to count ("connectivity.json"); "" = any
  OutputKind kind = OutputKind::kJson;
  bool checks_kind = false;          //!< files: the bytes must be toponav's `kind`
  std::vector<OutputEntry> inside;   //!< folders: what they may hold
  bool checks_inside = false;        //!< folders: false = anything (a cache's own folders only)
};

/// @brief Everything a command may write into its output folder.
using OutputLayout = std::vector<OutputEntry>;

/// @brief `path` without trailing slashes ("frames/" → "frames"; "/" stays "/").
std::filesystem::path without_trailing_slash(const std::filesystem::path& path);

/// @brief What `path` is when it exists and is neither a regular file nor a folder, symbolic links
/// followed ("a device", "a FIFO", "a socket", "not a regular file"; "a symbolic link to nothing"
/// for a dangling one); "" otherwise. Outputs are never written over such a path, --force or not:
/// renaming onto a device replaces the device node, not what it stands for.
std::string special_file_kind(const std::filesystem::path& path);

/// @brief An output path with a symbolic link at its end resolved to what it points to (so the
/// output replaces the linked file or folder and the link stays); any other path unchanged.
std::filesystem::path through_link(const std::filesystem::path& path);

/// @brief Whether the entry `entry` (a path inside an output folder) is one `layout` declares,
/// and, for a folder, everything in it is one its declaration holds.
bool layout_covers(const OutputLayout& layout, const std::filesystem::path& entry);

/// @brief Checks an output folder before any work: its parent exists and is writable or can be
/// created; an existing folder holds only entries of `layout`; an existing non-folder is refused.
/// `force` accepts a folder holding other entries, and a file in its place (both are replaced).
/// @return the folder's path without trailing slashes — use it for the rest of the command
/// @throws Error "<out>: <problem>" in one line, e.g. "results: exists and holds files toponav did
///   not write (gpm/, oracle/); choose another --out or pass --force"
std::filesystem::path check_output_folder(const std::filesystem::path& out, const OutputLayout& layout, bool force);


/// @brief check_output_folder's checks of a folder whose parts the command claims one by one as
/// it writes them (`demo`'s out/: its building sets, episodes and demo/<id>/), without claiming the
/// folder itself: another toponav may read the sets it only reuses, or write beside them.
std::filesystem::path check_output_root(const std::filesystem::path& out, const OutputLayout& layout, bool force);

/// @brief The comment every MP4 toponav writes carries in its 'moov' box (app/debugger's encoder
/// sets it; not_written_by_toponav looks for it).
inline constexpr char kVideoComment[] = "written by toponav";

/// @brief Why the existing file `path` is not one toponav wrote as `kind`, as a clause ("is not
/// a PNG image", "is a PNG image holding a 'tEXt' chunk, which toponav never writes"); "" when it
/// may be. By the bytes toponav writes: a PNG of image chunks only (OpenCV's encoder; other
/// programs add metadata chunks), JSON indented by one or two spaces (nlohmann's dump), an MP4
/// ('ftyp' box first, kVideoComment in its 'moov' box, or, for videos of toponav before that
/// comment, the 'ftyp' box FFmpeg 5.1 writes), a DOT beginning "graph scene {" (export's), a
/// weight file's magic. A file another program wrote in exactly that layout cannot be told apart
/// and is replaced.
std::string not_written_by_toponav(const std::filesystem::path& path, OutputKind kind);

/// @brief Checks an output file before any work: not an existing folder, no trailing slash, its
/// folder exists and is writable or can be created, and an existing file is empty or of `kind`
/// (it is replaced atomically later).
/// @throws Error "<out>: <problem>" in one line, e.g. "notes.txt: exists and is not a JSON file,
///   so toponav did not write it; remove it or choose another path"
void check_output_file(const std::filesystem::path& out, OutputKind kind);

/// @brief While one is alive (main opens one around each command), every output path that
/// check_output_file and check_output_folder accept is remembered, and check_input_file refuses
/// an input that is one of them or lies inside one: a command never reads what it is about to
/// replace (`episodes --buildings B --out B/x/building.json`, `merge S0 S1 --out S0`, `eval
/// --episodes E --out E --force`). Without one (library calls, tests) nothing is remembered.
/// Each output is also locked for the command (flock on ".NAME.tmp-lock" beside it, removed at
/// the end): a second toponav that checks the same output, or reads a file in it, is refused
/// while the first runs ("another toponav (pid N) is writing it now"), so two runs never mix in
/// one output. The folders of the files a command reads are share-locked (flock LOCK_SH on the
/// folder, at most 256 and at most an eighth of the descriptor limit; local filesystems only: a
/// folder's flock does not reach other NFS clients, a lock file's does), and an existing output folder is looked through before it is replaced:
/// a reader's lock on it or on a folder below it, or a held lock file below it (another run
/// writing inside), refuses the command ("another toponav (pid N) is reading it now").
class OutputClaims {
 public:
  OutputClaims();
  ~OutputClaims();
  OutputClaims(const OutputClaims&) = delete;
  OutputClaims& operator=(const OutputClaims&) = delete;
};

/// @brief Takes the lock of an output claimed while its folder did not exist yet (StagingDir calls
/// it once it has made that folder): a no-op for any other path.
/// @throws Error "<out>: another toponav (pid N) is writing it now; …"
void lock_claimed_output(const std::filesystem::path& out);

/// @brief Lets the command read what lies inside `out`, an output it continues rather than
/// replaces (`eval --resume`'s run, `demo`'s reused folders), for as long as the scope is open.
void allow_reading_output(const std::filesystem::path& out);

/// @brief check_input_file's test: throws Error "<input>: is also this command's output, …" when
/// `input` is, or lies inside, an output remembered by the open OutputClaims.
void refuse_reading_an_output(const std::filesystem::path& input);

/// @brief Refuses two outputs of one command at one path, or one inside the other, given as
/// (flag, path) pairs; empty paths are skipped.
/// @throws Error "<path>: is given as both --a and --b (…); each output needs a path of its own"
void refuse_same_output(const std::vector<std::pair<std::string, std::filesystem::path>>& outputs);

}  // namespace toponav
