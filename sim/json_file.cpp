#include "sim/json_file.h"

#include <fstream>
#include <random>

#include "sim/error.h"

namespace toponav::sim {
namespace fs = std::filesystem;

nlohmann::json read_json_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's messages start with "[json.exception.parse_error.101] "; keep the useful part.
    if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    throw Error(file.string(), "malformed JSON: " + what);
  }
}

void write_text_atomically(const fs::path& file, const std::string& text) {
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(file.string(), "cannot create its folder: " + ec.message());
  const fs::path tmp = dir / ("." + file.filename().string() + ".tmp-" + std::to_string(std::random_device{}()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw Error(file.string(), "cannot write");
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(file.string(), "cannot rename temp file into place");
  }
}

void write_json_atomically(const fs::path& file, const nlohmann::json& j, int indent) {
  write_text_atomically(file, j.dump(indent) + "\n");
}

}  // namespace toponav::sim
