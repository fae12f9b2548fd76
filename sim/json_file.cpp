#include "sim/json_file.h"

#include <fstream>

#include "core/atomic_file.h"
#include "core/input_path.h"
#include "sim/error.h"

namespace toponav::sim {
namespace fs = std::filesystem;

std::string json_problem(const std::exception& e) {
  // nlohmann's messages start with "[json.exception.parse_error.101] "; keep the useful part
  std::string what = e.what();
  if (const size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
  return what;
}

nlohmann::json read_json_file(const fs::path& file) {
  // a folder opens as a stream on Linux and fails inside the first read ("basic_filebuf::underflow")
  toponav::check_input_file(file, "JSON file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open (" + toponav::open_failure(file) + ")");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers out of range (1e400)
    throw Error(file.string(), "malformed JSON: " + json_problem(e));
  } catch (const std::ios_base::failure& e) {
    throw Error(file.string(), std::string("cannot read: ") + e.what());
  }
}

void write_text_atomically(const fs::path& file, const std::string& text) { toponav::write_file_atomically(file, text); }

void write_json_atomically(const fs::path& file, const nlohmann::json& j, int indent) {
  write_text_atomically(file, j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

void write_json_array_atomically(const fs::path& file, size_t count, const std::function<nlohmann::json(size_t)>& element) {
  if (count == 0) return write_text_atomically(file, "[]\n");
  toponav::write_stream_atomically(file, [&](std::ostream& out) {
      out << "[\n";
      for (size_t i = 0; i < count; ++i) {
        // one level deeper than on its own: every line of its dump one space further in (a
        // newline inside a JSON string is written escaped, so each '\n' here ends a line)
        std::string text = element(i).dump(1, ' ', false, nlohmann::json::error_handler_t::replace);
        out << ' ';
        for (char c : text) {
          out << c;
          if (c == '\n') out << ' ';
        }
        out << (i + 1 < count ? ",\n" : "\n");
      }
      out << "]\n";
  });
}

}  // namespace toponav::sim
