// libFuzzer harnesses for every parser of toponav's input files, one executable per parser
// (fuzz/CMakeLists.txt builds this file once per TOPONAV_FUZZ_<NAME>). Parsers read files, so
// each input is written to a file of the process's own and read back. A parser may refuse an
// input only with a toponav::Error (the one-line "<file>: <problem>"); any other exception, a
// crash or a sanitizer report is a bug libFuzzer stops on. Seeds: fuzz/seeds/<name>/.
#include <unistd.h>
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.h"
#include "engine/episode.h"
#include "engine/eval_run.h"
#include "engine/instruction.h"
#include "engine/results_csv.h"
#include "engine/results_io.h"
#include "engine/trace.h"
#include "engine/type_markov.h"
#include "models/room_classifier.h"
#include "models/same_room.h"
#include "models/view_net.h"
#include "models/weights_io.h"
#include "sim/building_io.h"
#include "sim/import/mesh_import.h"

namespace fs = std::filesystem;

namespace {

const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("toponav_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d / "b");
    return d;
  }();
  return dir;
}

void write(const fs::path& file, const uint8_t* data, size_t size) {
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

/// A seed file of another input the parser reads beside the fuzzed one (a building's
/// connectivity when its labels are fuzzed), from fuzz/seeds/.
void copy_seed(const char* seed, const fs::path& to) {
  fs::copy_file(fs::path(TOPONAV_FUZZ_SEEDS) / seed, to, fs::copy_options::overwrite_existing);
}

/// Runs `parse`; a toponav::Error is a refusal (fine), anything else escapes to libFuzzer.
template <class F>
void parse(F f) {
  try {
    f();
  } catch (const toponav::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace toponav;
  const fs::path& d = scratch();
#if defined(TOPONAV_FUZZ_CONNECTIVITY)
  write(d / "b" / "connectivity.json", data, size);
  fs::remove(d / "b" / "vp2room_label.json");
  parse([&] { sim::load_nav_graph(d / "b", "b"); });
#elif defined(TOPONAV_FUZZ_VP2ROOM)
  copy_seed("fixed/connectivity.json", d / "b" / "connectivity.json");
  write(d / "b" / "vp2room_label.json", data, size);
  parse([&] { sim::load_nav_graph(d / "b", "b"); });
#elif defined(TOPONAV_FUZZ_BUILDING)
  copy_seed("fixed/connectivity.json", d / "b" / "connectivity.json");
  copy_seed("fixed/vp2room_label.json", d / "b" / "vp2room_label.json");
  write(d / "b" / "building.json", data, size);
  parse([&] { sim::load_building(d / "b", /*load_mesh=*/false); });
#elif defined(TOPONAV_FUZZ_EPISODES)
  write(d / "episodes.json", data, size);
  parse([&] { engine::load_episodes(d / "episodes.json"); });
#elif defined(TOPONAV_FUZZ_RESULTS)
  // the one input read as each file of a results folder
  for (const char* name : {"results.json", "outcomes.json", "metrics.json", "run.json"}) write(d / name, data, size);
  parse([&] { engine::load_results(d / "results.json"); });
  parse([&] { engine::load_outcomes(d / "outcomes.json"); });
  parse([&] { engine::load_metrics(d / "metrics.json"); });
  parse([&] { engine::load_eval_run(d / "run.json"); });
#elif defined(TOPONAV_FUZZ_RESULTS_CSV)
  write(d / "outcomes.csv", data, size);
  write(d / "metrics.csv", data, size);
  parse([&] { engine::load_outcomes_csv(d / "outcomes.csv"); });
  parse([&] { engine::load_metrics_csv(d / "metrics.csv"); });
#elif defined(TOPONAV_FUZZ_TRACE)
  write(d / "trace.json", data, size);
  parse([&] { engine::load_trace(d / "trace.json"); });
#elif defined(TOPONAV_FUZZ_WEIGHTS)
  write(d / "w.tnw", data, size);
  parse([&] { models::read_weights(d / "w.tnw"); });
  // and once more with the size field and the CRC made right, so mutations reach the tensors
  // behind the checksum instead of stopping at it
  if (size >= 28) {
    std::string fixed(reinterpret_cast<const char*>(data), size);
    const uint64_t n = size;
    std::memcpy(&fixed[12], &n, 8);
    const uint32_t crc = static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(fixed.data()), static_cast<uInt>(size - 4)));
    std::memcpy(&fixed[size - 4], &crc, 4);
    write(d / "w.tnw", reinterpret_cast<const uint8_t*>(fixed.data()), size);
    parse([&] { models::read_weights(d / "w.tnw"); });
    // the loaders that build a network from the file's own architecture numbers
    parse([&] { models::SameRoomNet::load(d / "w.tnw"); });
    parse([&] { models::ViewNet::load(d / "w.tnw"); });
    parse([&] { models::RoomClassifier::load(d / "w.tnw"); });
  }
#elif defined(TOPONAV_FUZZ_REGIONS)
  write(d / "regions.json", data, size);
  parse([&] { sim::read_regions_file(d / "regions.json"); });
#elif defined(TOPONAV_FUZZ_TYPE_MARKOV)
  write(d / "type_markov.json", data, size);
  parse([&] { engine::load_type_markov(d / "type_markov.json"); });
#elif defined(TOPONAV_FUZZ_INSTRUCTION)
  parse([&] { engine::parse_instruction(std::string_view(reinterpret_cast<const char*>(data), size)); });
#else
#error "define one TOPONAV_FUZZ_<PARSER>"
#endif
  return 0;
}
