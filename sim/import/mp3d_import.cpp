#include "sim/import/mp3d_import.h"

#include <charconv>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/input_path.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "sim/import/mp3d_format.h"
#include "sim/region_codes.h"
#include "sim/room_graph.h"

namespace toponav::sim {
namespace fs = std::filesystem;
// ordered_json keeps each object's key order, so copies read like the originals.
using json = nlohmann::ordered_json;

namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string read_text(const fs::path& file) {
  toponav::check_input_file(file, "JSON file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string(), "cannot open (" + toponav::open_failure(file) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw Error(file.string(), "read failed");
  return text.str();
}

json parse_json(const std::string& text, const fs::path& file) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // parse errors and out-of-range numbers
    throw Error(file.string(), "malformed JSON: " + one_line(json_problem(e)));
  }
}

void write_text(const fs::path& file, const std::string& text) {
  toponav::write_file_atomically(file, text);  // its errors carry the system's reason (a full disk)
}

bool valid_scan_id(const std::string& id) {
  // MP3D's ids are 11 letters and digits; a folder name of letters, digits, '_', '-' and '.' in general
  if (id.empty() || id == "." || id == "..") return false;
  for (char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') return false;
  return true;
}

}  // namespace

struct Mp3dSource::Impl {
  fs::path connectivity_dir;
  fs::path labels_file;
  json labels;

  fs::path connectivity_file(const std::string& scan) const {
    return connectivity_dir / (scan + "_connectivity.json");
  }

  /// Reads and validates a scan; `text` (if given) receives the connectivity file's bytes.
  NavGraph parse(const std::string& scan, std::string* text = nullptr) const {
    const fs::path file = connectivity_file(scan);
    if (!fs::is_regular_file(file))
      throw Error(file.string(), "missing connectivity file for scan " + scan);
    const json& info = labels["pano_info"];
    if (!info.contains(scan)) throw Error(labels_file.string(), "pano_info has no scan " + scan);
    std::string bytes = read_text(file);
    NavGraph g = parse_connectivity(parse_json(bytes, file), file);
    apply_labels(info[scan], scan, labels_file, g);
    if (text) *text = std::move(bytes);
    return g;
  }
};

Mp3dSource::Mp3dSource(const fs::path& connectivity_dir, const fs::path& labels_file)
    : impl_(std::make_unique<Impl>()) {
  if (!fs::is_directory(connectivity_dir))
    throw Error(connectivity_dir.string(), "not a folder of <scan>_connectivity.json files");
  impl_->connectivity_dir = connectivity_dir;
  impl_->labels_file = labels_file;
  impl_->labels = parse_json(read_text(labels_file), labels_file);
  const json& l = impl_->labels;
  if (!l.is_object() || !l.contains("label_info") || !l["label_info"].is_object())
    throw Error(labels_file.string(), "lacks a label_info object");
  if (!l.contains("pano_info") || !l["pano_info"].is_object())
    throw Error(labels_file.string(), "lacks a pano_info object");
}

Mp3dSource::~Mp3dSource() = default;
Mp3dSource::Mp3dSource(Mp3dSource&&) noexcept = default;
Mp3dSource& Mp3dSource::operator=(Mp3dSource&&) noexcept = default;

fs::path Mp3dSource::connectivity_file(const std::string& scan) const { return impl_->connectivity_file(scan); }

bool Mp3dSource::has_labels(const std::string& scan) const { return impl_->labels["pano_info"].contains(scan); }

std::vector<std::string> Mp3dSource::available_scans() const {
  std::vector<std::string> out;
  for (const auto& [scan, panos] : impl_->labels["pano_info"].items())
    if (valid_scan_id(scan) && fs::is_regular_file(impl_->connectivity_file(scan)))
      out.push_back(scan);
  return out;
}

NavGraph Mp3dSource::read_scan(const std::string& scan) const { return impl_->parse(scan); }

NavGraph Mp3dSource::copy_scan(const std::string& scan, const fs::path& dir) const {
  std::string conn;
  NavGraph g = impl_->parse(scan, &conn);
  json panos = json::object();
  panos[scan] = impl_->labels["pano_info"][scan];
  json labels = json::object();
  labels["label_info"] = impl_->labels["label_info"];
  labels["pano_info"] = std::move(panos);
  fs::create_directories(dir);
  // Every entry is kept as it is, in order, so the file's bytes are the copy.
  write_text(dir / "connectivity.json", conn);
  write_text(dir / "vp2room_label.json", labels.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return g;
}

std::vector<std::string> read_scan_list(const fs::path& file) {
  toponav::check_input_file(file, "scan list");
  std::ifstream in(file);
  if (!in) throw Error(file.string(), "cannot open (" + toponav::open_failure(file) + ")");
  std::vector<std::string> out;
  std::set<std::string> seen;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    const std::string id = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
    const std::string at = "line " + std::to_string(number);
    if (!valid_scan_id(id)) throw Error(file.string(), at + ": \"" + id + "\" is not a scan id");
    if (!seen.insert(id).second) throw Error(file.string(), at + ": duplicate scan id " + id);
    out.push_back(id);
  }
  if (out.empty()) throw Error(file.string(), "lists no scans");
  return out;
}

std::vector<std::string> connectivity_warnings(const NavGraph& nav) {
  std::vector<std::string> out;
  const int n = nav.size();
  int included = 0, start = -1;
  for (int i = 0; i < n; ++i)
    if (nav.viewpoints[i].included) ++included, start = start < 0 ? i : start;
  if (start >= 0) {
    std::vector<char> seen(n, 0);
    std::vector<int> stack{start};
    seen[start] = 1;
    int reached = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (int j = 0; j < n; ++j)
        if (!seen[j] && nav.viewpoints[j].included && (nav.unobstructed[i][j] || nav.unobstructed[j][i]))
          seen[j] = 1, ++reached, stack.push_back(j);
    }
    if (reached < included)
      out.push_back("viewpoint graph not connected: " + std::to_string(included - reached) + " of " +
                    std::to_string(included) + " included viewpoints unreachable from " +
                    nav.viewpoints[start].id);
  }
  const RoomGraph rooms(nav);
  if (!rooms.connected()) {
    int isolated = 0;
    for (int i = 0; i < rooms.size(); ++i) isolated += rooms.degree(i) == 0;
    out.push_back("room graph not connected (" + std::to_string(rooms.size()) + " rooms, " +
                  std::to_string(isolated) + " isolated)");
  }
  return out;
}

Mp3dImportResult import_mp3d(const Mp3dImportConfig& config, const ProgressFn& progress) {
  const Mp3dSource source(config.connectivity_dir, config.labels_file);
  Mp3dImportResult result;
  result.scans = config.scans_file.empty() ? source.available_scans() : read_scan_list(config.scans_file);
  if (result.scans.empty())
    throw Error(config.labels_file.string(), "no scan has a connectivity file in " +
                                                 config.connectivity_dir.string());
  const fs::path out = toponav::without_trailing_slash(config.out_dir);
  if (out.empty()) throw Error("", "--out is empty");
  // every listed scan is checked before the first is copied: a bad one fails now, with nothing printed before it
  for (const std::string& scan : result.scans) {
    if (!fs::is_regular_file(source.connectivity_file(scan)))
      throw Error(source.connectivity_file(scan).string(), "missing connectivity file for scan " + scan);
    if (!source.has_labels(scan)) throw Error(config.labels_file.string(), "pano_info has no scan " + scan);
  }
  toponav::StagingDir staging(out);
  const size_t total = result.scans.size();
  for (size_t k = 0; k < total; ++k) {
    const std::string& scan = result.scans[k];
    if (progress) progress("scan " + std::to_string(k + 1) + "/" + std::to_string(total) + ": " + scan);
    const NavGraph g = source.copy_scan(scan, staging.path() / scan);
    for (const std::string& w : connectivity_warnings(g)) result.warnings.push_back(scan + ": " + w);
  }
  staging.commit();
  return result;
}

}  // namespace toponav::sim
