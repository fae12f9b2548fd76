#pragma once
/// @file
/// @brief Navigation episodes in the R2R / REVERIE file format (DESIGN.md Conventions).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace toponav::engine {

enum class Task { kArea, kObject };

/// @brief One episode: a start, a goal and its instructions.
struct Episode {
  std::string scan;                      //!< building id
  std::string path_id;                   //!< unique in the file (written as in the source file)
  bool path_id_is_number = false;        //!< path_id was a JSON integer (REVERIE, R2R); written back as one
  std::vector<std::string> path;         //!< shortest path start → nearest goal viewpoint, start first
  double heading = 0.0;                  //!< start heading, radians
  std::vector<std::string> instructions;
  char goal_region_label = 0;            //!< MP3D code of the goal room type; 0 when unknown
  std::optional<int> obj_id;             //!< REVERIE objId for object goals
  std::string goal_object_class;         //!< class of the target object ("" for room goals)
  std::string id;                        //!< REVERIE's "id" ("<path_id>_<objId>"), unique where path_id is not

  Task task() const { return obj_id ? Task::kObject : Task::kArea; }
  const std::string& start() const { return path.front(); }
  /// @brief "<path_id>_<k>", the results' instr_id of instruction k; "<id>_<k>" for REVERIE
  /// episodes, whose path_id repeats over the targets of one path (REVERIE's own instr_id).
  std::string instr_id(size_t k) const { return (id.empty() ? path_id : id) + "_" + std::to_string(k); }
};

/// @brief Reads an episodes file: our own format, or real REVERIE files (`id`, no
/// `goal_region_label`; the goal room then comes from parsing the first instruction).
/// A REVERIE goal is read from the first instruction that names a room (InstructionGoal); it
/// stays 0 when none does. Uniqueness is checked on `id` where episodes have one (REVERIE
/// repeats path_id over the targets of a path), else on path_id.
/// @throws sim::Error naming the file and the problem (malformed JSON, missing fields,
/// duplicate path_id, an empty path, an unknown region code)
std::vector<Episode> load_episodes(const std::filesystem::path& file);

/// @brief Writes episodes as a JSON array, atomically (temp file, then rename).
void save_episodes(const std::vector<Episode>& episodes, const std::filesystem::path& file);

/// @brief The longest instr_id an episodes file may hold (bytes): eval names a trace after it
/// ("<id>.json") and render a video ("<id>.mp4", written as ".<id>.mp4.tmp-<16 hex>.mp4"), and
/// a file name has at most 255 bytes.
constexpr size_t kMaxInstrIdBytes = 225;

/// @brief eval's trace file name for an instr_id (path separators replaced, ".json").
std::string trace_file_name(const std::string& instr_id);

}  // namespace toponav::engine
