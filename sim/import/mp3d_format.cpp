#include "sim/import/mp3d_format.h"

#include <charconv>
#include <cmath>
#include <set>

#include "sim/bounds.h"
#include "sim/error.h"
#include "sim/region_codes.h"

namespace toponav::sim {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

/// A decimal integer written as a string ("3", "-1"), as region_index values are.
bool parse_decimal(const std::string& s, int& out) {
  const size_t digits = s.size() - (!s.empty() && s[0] == '-');
  if (digits == 0 || digits > 9) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

/// Why a row-major 4×4 connectivity pose is not a rigid transform with a float-safe translation,
/// or null: real MP3D rotations are orthonormal to 6e-6 (8,786 poses), so 1e-3 is generous.
const char* not_rigid(const json& p) {
  double m[16];
  for (int k = 0; k < 16; ++k) {
    m[k] = p[static_cast<size_t>(k)].get<double>();
    if (!std::isfinite(m[k])) return "a non-finite entry";
  }
  for (int k = 0; k < 3; ++k)
    if (std::abs(m[4 * k + 3]) > kMaxCoordinate) return "translation beyond 1e6 m";
  if (std::abs(m[12]) > 1e-6 || std::abs(m[13]) > 1e-6 || std::abs(m[14]) > 1e-6 || std::abs(m[15] - 1.0) > 1e-6)
    return "last row is not 0 0 0 1";
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double d = 0.0;
      for (int k = 0; k < 3; ++k) d += m[4 * k + a] * m[4 * k + b];
      if (std::abs(d - (a == b ? 1.0 : 0.0)) > 1e-3) return "rotation is not orthonormal";
    }
  const double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);
  if (det < 0) return "rotation is a reflection";
  return nullptr;
}

std::vector<uint8_t> bool_array(const json& j, size_t n, const fs::path& file,
                                const std::string& what) {
  if (!j.is_array() || j.size() != n)
    throw Error(file.string(), what + " must be a boolean array of length " + std::to_string(n));
  std::vector<uint8_t> out(n);
  for (size_t i = 0; i < n; ++i) {
    if (!j[i].is_boolean()) throw Error(file.string(), what + " holds a non-boolean");
    out[i] = j[i].get<bool>() ? 1 : 0;
  }
  return out;
}

/// Checks MatterSim's connectivity format and builds the graph (labels not yet applied).
}  // namespace

NavGraph parse_connectivity(const json& conn, const fs::path& file) {
  if (!conn.is_array()) throw Error(file.string(), "expected a JSON array of viewpoints");
  const size_t n = conn.size();
  NavGraph g;
  std::set<std::string> ids;
  for (size_t i = 0; i < n; ++i) {
    const json& e = conn[i];
    const std::string at = "entry " + std::to_string(i);
    if (!e.is_object() || !e.contains("image_id") || !e["image_id"].is_string() ||
        e["image_id"].get<std::string>().empty())
      throw Error(file.string(), at + " lacks a string image_id");
    Viewpoint vp;
    vp.id = e["image_id"].get<std::string>();
    if (!ids.insert(vp.id).second) throw Error(file.string(), at + ": duplicate image_id " + vp.id);
    const std::string where = at + " (" + vp.id + ")";
    if (!e.contains("pose") || !e["pose"].is_array() || e["pose"].size() != 16)
      throw Error(file.string(), where + ": pose must hold 16 numbers");
    for (const json& x : e["pose"])
      if (!x.is_number()) throw Error(file.string(), where + ": pose holds a non-number");
    const json& pose = e["pose"];
    if (const char* why = not_rigid(pose)) throw Error(file.string(), where + ": pose is not a rigid transform (" + why + ")");
    vp.position = {pose[3].get<double>(), pose[7].get<double>(), pose[11].get<double>()};
    if (!e.contains("included") || !e["included"].is_boolean())
      throw Error(file.string(), where + ": lacks a boolean included");
    vp.included = e["included"].get<bool>();
    if (e.contains("height")) {  // the camera's height above the floor: 0.04 .. 8.05 m in the 72 real scans
      if (!e["height"].is_number() || !(e["height"].get<double>() >= 0.0 && e["height"].get<double>() <= 100.0))
        throw Error(file.string(), where + ": height is not a number of metres in [0, 100]");
      vp.height = e["height"].get<double>();
    }
    if (!e.contains("unobstructed"))
      throw Error(file.string(), where + ": lacks unobstructed");
    g.unobstructed.push_back(bool_array(e["unobstructed"], n, file, where + ": unobstructed"));
    g.visible.push_back(e.contains("visible") ? bool_array(e["visible"], n, file, where + ": visible")
                                              : std::vector<uint8_t>(n, 0));
    g.viewpoints.push_back(vp);
  }
  // Paths go both ways: a one-way edge makes shortest paths (and every SPL of a run) undefined.
  // Every real MP3D file is symmetric (all 72 here).
  for (size_t i = 0; i < g.unobstructed.size(); ++i)
    for (size_t j = i + 1; j < g.unobstructed.size(); ++j)
      if (g.unobstructed[i][j] != g.unobstructed[j][i])
        throw Error(file.string(), "entry " + std::to_string(i) + " (" + g.viewpoints[i].id + "): unobstructed[" +
                                       std::to_string(j) + "] is " + (g.unobstructed[i][j] ? "true" : "false") + " but entry " +
                                       std::to_string(j) + "'s unobstructed[" + std::to_string(i) + "] is not (edges go both ways)");
  return g;
}

/// Checks one scan's pano_info entries and applies them to the graph.
void apply_labels(const json& panos, const std::string& scan, const fs::path& file, NavGraph& g) {
  if (!panos.is_object()) throw Error(file.string(), "pano_info." + scan + " is not an object");
  for (const auto& [vid, entry] : panos.items()) {
    const std::string at = "pano_info." + scan + "." + vid;
    auto idx = g.find(vid);
    if (!idx) throw Error(file.string(), at + ": dangling viewpoint id (not in connectivity)");
    if (!entry.is_object()) throw Error(file.string(), at + " is not an object");
    if (!entry.contains("region_index") || !entry["region_index"].is_string())
      throw Error(file.string(), at + ": region_index must be a decimal string");
    if (!entry.contains("region_label") || !entry["region_label"].is_string())
      throw Error(file.string(), at + ": lacks a string region_label");
    const std::string index = entry["region_index"].get<std::string>();
    const std::string code = entry["region_label"].get<std::string>();
    int region = -1;
    if (!parse_decimal(index, region))
      throw Error(file.string(), at + ": region_index \"" + index + "\" is not a decimal string");
    if (code != "-" && !region_code_index(code))
      throw Error(file.string(), at + ": unknown region code \"" + code + "\"");
    Viewpoint& vp = g.viewpoints[*idx];
    if (code == "-" || region < 0) continue;  // MP3D's "no label" / no region: in no room
    vp.region_index = region;
    vp.region_code = code[0];
  }
}

}  // namespace toponav::sim
