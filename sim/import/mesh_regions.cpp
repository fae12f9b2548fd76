// REGIONS.json of import-mesh: reading, validation, conversion to the world frame, and the
// "smallest region wins" lookup.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/bounds.h"
#include "sim/json_file.h"
#include "sim/error.h"
#include "sim/import/mesh_import.h"
#include "sim/region_codes.h"

namespace toponav::sim {
namespace fs = std::filesystem;
using nlohmann::json;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vector2d>& poly) {
  double a = 0.0;
  for (size_t i = 0; i < poly.size(); ++i) a += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}

bool on_segment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a, ap = p - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return ap.squaredNorm() < 1e-18;
  if (std::abs(cross(ab, ap)) > 1e-9 * std::sqrt(len2)) return false;
  const double t = ap.dot(ab) / len2;
  return t >= -1e-12 && t <= 1.0 + 1e-12;
}

/// Proper or touching intersection of segments ab and cd.
bool segments_meet(const Vector2d& a, const Vector2d& b, const Vector2d& c, const Vector2d& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return on_segment(c, a, b) || on_segment(d, a, b) || on_segment(a, c, d) || on_segment(b, c, d);
}

/// Empty when the polygon is simple with a non-zero area, else the problem.
std::string polygon_problem(const std::vector<Vector2d>& poly) {
  const size_t n = poly.size();
  if (n < 3) return "polygon needs at least 3 points";
  for (size_t i = 0; i < n; ++i)
    if ((poly[i] - poly[(i + 1) % n]).norm() < 1e-9) return "polygon repeats a point";
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (!adjacent && segments_meet(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]))
        return "polygon crosses itself (edges " + std::to_string(i) + " and " + std::to_string(j) + ")";
    }
  if (std::abs(signed_area(poly)) < 1e-6) return "polygon has no area";
  return "";
}

/// A coordinate in metres: finite, and within ±1e6 m as every pose is (a box of ±1e308 would
/// reach the ray tracer as infinities).
double finite_number(const json& j, const std::string& what, const fs::path& file) {
  if (!j.is_number() || !std::isfinite(j.get<double>()))
    throw Error(file.string(), what + " must be a finite number");
  if (std::abs(j.get<double>()) > kMaxCoordinate) throw Error(file.string(), what + " lies beyond 1e6 m");
  return j.get<double>();
}

Vector3d point3(const json& j, const std::string& what, const fs::path& file) {
  if (!j.is_array() || j.size() != 3) throw Error(file.string(), what + " must be [x, y, z]");
  return {finite_number(j[0], what, file), finite_number(j[1], what, file),
          finite_number(j[2], what, file)};
}

RegionSpec parse_region(const json& r, size_t i, char up, const fs::path& file) {
  std::string at = "region " + std::to_string(i);
  if (!r.is_object()) throw Error(file.string(), at + " is not an object");
  if (!r.contains("name") || !r["name"].is_string())
    throw Error(file.string(), at + " lacks a string \"name\"");
  RegionSpec s;
  s.name = r["name"].get<std::string>();
  // a newline in a name split every message that quotes it over two lines
  if (std::any_of(s.name.begin(), s.name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw Error(file.string(), at + ": \"name\" holds a control character (a newline, tab, ...)");
  at += " ('" + s.name + "')";
  if (!r.contains("code") || !r["code"].is_string())
    throw Error(file.string(), at + " lacks a string \"code\"");
  const std::string code = r["code"].get<std::string>();
  if (!region_code_index(code)) throw Error(file.string(), at + ": unknown region code '" + code + "'");
  s.code = code[0];

  const bool box = r.contains("min") || r.contains("max");
  const bool poly = r.contains("polygon") || r.contains("floor") || r.contains("ceiling");
  if (box == poly)
    throw Error(file.string(), at + ": give either \"min\"/\"max\" or \"polygon\"/\"floor\"/\"ceiling\"");
  if (box) {
    if (!r.contains("min") || !r.contains("max")) throw Error(file.string(), at + " needs both \"min\" and \"max\"");
    const Vector3d lo = point3(r["min"], at + ": min", file), hi = point3(r["max"], at + ": max", file);
    for (int k = 0; k < 3; ++k)
      if (!(lo[k] < hi[k]))
        throw Error(file.string(), at + ": min > max (min must be below max on every axis)");
    const Vector3d a = source_to_world(lo, up), b = source_to_world(hi, up);
    const Vector3d wmin = a.cwiseMin(b), wmax = a.cwiseMax(b);
    s.is_box = true;
    s.footprint = {{wmin.x(), wmin.y()}, {wmax.x(), wmin.y()}, {wmax.x(), wmax.y()}, {wmin.x(), wmax.y()}};
    s.z0 = wmin.z();
    s.z1 = wmax.z();
    return s;
  }
  if (!r.contains("polygon") || !r.contains("floor") || !r.contains("ceiling"))
    throw Error(file.string(), at + " needs \"polygon\", \"floor\" and \"ceiling\"");
  const json& pts = r["polygon"];
  if (!pts.is_array()) throw Error(file.string(), at + ": polygon must be an array of [a, b] points");
  for (const json& p : pts) {
    if (!p.is_array() || p.size() != 2)
      throw Error(file.string(), at + ": polygon points must be [a, b] pairs");
    const double u = finite_number(p[0], at + ": polygon point", file);
    const double v = finite_number(p[1], at + ": polygon point", file);
    // (u, v) are the horizontal source coordinates: (x, y) when z is up, (x, z) when y is up.
    const Vector3d w = up == 'y' ? source_to_world({u, 0.0, v}, up) : source_to_world({u, v, 0.0}, up);
    s.footprint.push_back({w.x(), w.y()});
  }
  if (const std::string problem = polygon_problem(s.footprint); !problem.empty())
    throw Error(file.string(), at + ": bad polygon: " + problem);
  s.z0 = finite_number(r["floor"], at + ": floor", file);
  s.z1 = finite_number(r["ceiling"], at + ": ceiling", file);
  if (!(s.z0 < s.z1)) throw Error(file.string(), at + ": floor must be below ceiling");
  return s;
}

}  // namespace

Vector3d source_to_world(const Vector3d& p, char up) {
  // y-up files (glTF's convention): the same rotation read_mesh_glb applies.
  return up == 'y' ? Vector3d(p.x(), -p.z(), p.y()) : p;
}

bool RegionSpec::contains_xy(const Vector2d& q) const {
  if (is_box)
    return q.x() >= footprint[0].x() && q.x() <= footprint[2].x() && q.y() >= footprint[0].y() &&
           q.y() <= footprint[2].y();
  bool inside = false;
  const size_t n = footprint.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vector2d& a = footprint[i];
    const Vector2d& b = footprint[j];
    if (on_segment(q, a, b)) return true;
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

bool RegionSpec::contains(const Vector3d& p) const {
  return p.z() >= z0 && p.z() <= z1 && contains_xy(p.head<2>());
}

double RegionSpec::volume() const { return std::abs(signed_area(footprint)) * (z1 - z0); }

Box RegionSpec::bounds() const {
  Box b;
  b.min = {1e300, 1e300, z0};
  b.max = {-1e300, -1e300, z1};
  for (const Vector2d& q : footprint) {
    b.min.head<2>() = b.min.head<2>().cwiseMin(q);
    b.max.head<2>() = b.max.head<2>().cwiseMax(q);
  }
  return b;
}

int region_at(const std::vector<RegionSpec>& regions, const Vector3d& p) {
  int best = -1;
  double best_volume = 0.0;
  for (size_t i = 0; i < regions.size(); ++i) {
    if (!regions[i].contains(p)) continue;
    const double v = regions[i].volume();
    if (best < 0 || v < best_volume) best = static_cast<int>(i), best_volume = v;
  }
  return best;
}

RegionsFile read_regions_file(const fs::path& file) {
  const json root = read_json_file(file);
  RegionsFile out;
  try {
    if (!root.is_object()) throw Error(file.string(), "expected a JSON object");
    if (!root.contains("version") || !root["version"].is_number_integer())
      throw Error(file.string(), "lacks an integer \"version\"");
    const int version = root["version"].get<int>();
    if (version != kRegionsFileVersion)
      throw Error(file.string(), "unsupported version " + std::to_string(version) + " (expected " +
                                     std::to_string(kRegionsFileVersion) + ")");
    if (!root.contains("up") || !root["up"].is_string())
      throw Error(file.string(), "lacks \"up\" (\"y\" or \"z\")");
    const std::string up = root["up"].get<std::string>();
    if (up != "y" && up != "z")
      throw Error(file.string(), "unknown \"up\" '" + up + "' (expected \"y\" or \"z\")");
    out.up = up[0];
    if (!root.contains("regions") || !root["regions"].is_array() || root["regions"].empty())
      throw Error(file.string(), "lacks a non-empty \"regions\" array");
    const json& regions = root["regions"];
    for (size_t i = 0; i < regions.size(); ++i)
      out.regions.push_back(parse_region(regions[i], i, out.up, file));
  } catch (const json::exception& e) {
    throw Error(file.string(), "bad REGIONS.json: " + json_problem(e));
  }
  return out;
}

}  // namespace toponav::sim
