#include "sim/json_file.h"
#include "sim/import/mp3d_format.h"
#include "sim/building_io.h"
#include "sim/mesh_glb.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <tuple>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "sim/bounds.h"
#include "sim/error.h"
#include "sim/region_codes.h"

namespace toponav::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void write_text(const fs::path& file, const std::string& text) {
  toponav::write_file_atomically(file, text);  // its errors carry the system's reason (a full disk)
}

json box_json(const Box& b) {
  return {{"min", {b.min.x(), b.min.y(), b.min.z()}}, {"max", {b.max.x(), b.max.y(), b.max.z()}}};
}

Box parse_box(const json& j, const fs::path& file) {
  Box b;
  for (int k = 0; k < 3; ++k) {
    b.min[k] = j.at("min").at(k).get<double>();
    b.max[k] = j.at("max").at(k).get<double>();
    if (!(std::abs(b.min[k]) <= kMaxCoordinate && std::abs(b.max[k]) <= kMaxCoordinate)) throw Error(file.string(), "box corner beyond 1e6 m");
  }
  if ((b.min.array() > b.max.array()).any()) throw Error(file.string(), "box with min > max");
  return b;
}

}  // namespace

NavGraph load_nav_graph(const fs::path& dir, const std::string& building_id) {
  const fs::path conn_file = dir / "connectivity.json";
  const fs::path label_file = dir / "vp2room_label.json";
  if (!fs::is_directory(dir)) throw Error(dir.string(), "not a building directory");
  if (!fs::exists(conn_file)) {  // a folder of buildings given where one building belongs?
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
      if (e.is_directory(ec) && e.path().filename().string()[0] != '.' && fs::exists(e.path() / "connectivity.json", ec))
        throw Error(dir.string(), "is a folder of buildings, not a building; give one of them (e.g. " + e.path().string() + ")");
  }
  NavGraph g = parse_connectivity(read_json_file(conn_file), conn_file);
  if (fs::exists(label_file)) {
    const json labels = read_json_file(label_file);
    if (!labels.is_object() || !labels.contains("pano_info") || !labels["pano_info"].is_object())
      throw Error(label_file.string(), "lacks pano_info");
    const json& info = labels["pano_info"];
    if (!info.contains(building_id))
      throw Error(label_file.string(), "pano_info has no entry for building " + building_id);
    apply_labels(info[building_id], building_id, label_file, g);
  }
  return g;
}

void write_nav_files(const Building& b, const fs::path& dir) {
  const NavGraph& g = b.nav;
  const int n = g.size();
  std::ostringstream conn;
  conn << "[";
  char buf[64];
  for (int i = 0; i < n; ++i) {
    const Viewpoint& vp = g.viewpoints[i];
    conn << (i ? ",\n" : "\n") << "{\"image_id\":\"" << vp.id << "\",\"pose\":[";
    const double pose[16] = {1, 0, 0, vp.position.x(), 0, 1, 0, vp.position.y(),
                             0, 0, 1, vp.position.z(), 0, 0, 0, 1};
    for (int k = 0; k < 16; ++k) {
      std::snprintf(buf, sizeof buf, "%.6g", pose[k]);
      conn << (k ? "," : "") << buf;
    }
    conn << "],\"included\":" << (vp.included ? "true" : "false");
    std::snprintf(buf, sizeof buf, "%.4g", vp.height);
    conn << ",\"height\":" << buf << ",\"unobstructed\":[";
    for (int j = 0; j < n; ++j) conn << (j ? "," : "") << (g.unobstructed[i][j] ? "true" : "false");
    conn << "],\"visible\":[";
    for (int j = 0; j < n; ++j) conn << (j ? "," : "") << (g.visible[i][j] ? "true" : "false");
    conn << "]}";
  }
  conn << "\n]\n";
  write_text(dir / "connectivity.json", conn.str());

  json label_name = json::object(), label2index = json::object(), index2label = json::object();
  for (int i = 0; i < kNumRegionCodes; ++i) {
    const std::string c(1, kRegionCodes[i].code);
    label_name[c] = std::string(kRegionCodes[i].name);
    label2index[c] = i;
    index2label[std::to_string(i)] = c;
  }
  json panos = json::object();
  for (const Viewpoint& vp : g.viewpoints) {
    if (vp.region_index < 0) continue;
    std::snprintf(buf, sizeof buf, "%.6g", vp.position.x());
    std::string x = buf;
    std::snprintf(buf, sizeof buf, "%.6g", vp.position.y());
    std::string y = buf;
    std::snprintf(buf, sizeof buf, "%.6g", vp.position.z());
    std::string z = buf;
    panos[vp.id] = {{"region_index", std::to_string(vp.region_index)},
                    {"region_label", std::string(1, vp.region_code)},
                    {"position", {x, y, z}}};
  }
  json labels = {{"label_info", {{"label_name", label_name}, {"label2index", label2index},
                                 {"index2label", index2label}}},
                 {"pano_info", {{b.id, panos}}}};
  write_text(dir / "vp2room_label.json", labels.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

namespace {

void write_building_json(const Building& b, const fs::path& file) {
  json floors = json::array(), regions = json::array(), objects = json::array();
  for (const Floor& f : b.floors)
    floors.push_back({{"index", f.index}, {"z_floor", f.z_floor}, {"z_ceiling", f.z_ceiling}});
  for (const Region& r : b.regions) {
    json j = box_json(r.box);
    j["index"] = r.index;
    j["code"] = std::string(1, r.code);
    j["floor"] = r.floor;
    regions.push_back(j);
  }
  for (const Object& o : b.objects) {
    json j = box_json(o.box);
    j["id"] = o.id;
    j["class"] = o.cls;
    j["region"] = o.region;
    if (!o.models.empty()) {  // informative: the mesh holds the geometry
      j["models"] = o.models;
      j["heading"] = o.heading;
    }
    objects.push_back(j);
  }
  json root = {{"version", kBuildingJsonVersion}, {"id", b.id},
               {"camera_height", b.camera_height}, {"floors", floors},
               {"regions", regions},           {"objects", objects}};
  write_text(file, root.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

void read_building_json(Building& b, const fs::path& file) {
  const json root = read_json_file(file);
  try {
    if (!root.is_object() || !root.contains("version"))
      throw Error(file.string(), "lacks a version");
    const int version = root["version"].get<int>();
    if (version != kBuildingJsonVersion)
      throw Error(file.string(), "unsupported version " + std::to_string(version) + " (expected " +
                                     std::to_string(kBuildingJsonVersion) + ")");
    b.camera_height = root.value("camera_height", 1.5);
    if (!(b.camera_height > 0.0 && b.camera_height <= 10.0)) {
      char v[32];
      std::snprintf(v, sizeof v, "%g", b.camera_height);
      throw Error(file.string(), std::string("camera_height ") + v + " is not in (0, 10] m");
    }
    for (const json& f : root.at("floors")) {
      b.floors.push_back({f.at("index").get<int>(), f.at("z_floor").get<double>(),
                          f.at("z_ceiling").get<double>()});
      const Floor& fl = b.floors.back();
      if (fl.index < 0) throw Error(file.string(), "floor index " + std::to_string(fl.index) + " is negative (floors count from 0)");
      if (std::count_if(b.floors.begin(), b.floors.end(), [&](const Floor& o) { return o.index == fl.index; }) > 1)
        throw Error(file.string(), "floor " + std::to_string(fl.index) + " is listed twice");
      if (!(std::isfinite(fl.z_floor) && std::isfinite(fl.z_ceiling) && fl.z_ceiling > fl.z_floor))
        throw Error(file.string(), "floor " + std::to_string(fl.index) + ": z_ceiling must lie above z_floor (finite, m)");
    }
    for (const json& r : root.at("regions")) {
      Region reg;
      reg.index = r.at("index").get<int>();
      const std::string code = r.at("code").get<std::string>();
      if (!region_code_index(code))
        throw Error(file.string(), "region " + std::to_string(reg.index) + ": unknown region code '" +
                                       code + "'");
      reg.code = code[0];
      reg.floor = r.at("floor").get<int>();
      if (std::none_of(b.floors.begin(), b.floors.end(), [&](const Floor& f) { return f.index == reg.floor; }))
        throw Error(file.string(), "region " + std::to_string(reg.index) + " is on floor " + std::to_string(reg.floor) +
                                       ", which 'floors' does not list");
      reg.box = parse_box(r, file);
      b.regions.push_back(reg);
    }
    for (const json& o : root.at("objects")) {
      Object obj;
      obj.id = o.at("id").get<int>();
      obj.cls = o.at("class").get<std::string>();
      obj.region = o.at("region").get<int>();
      obj.box = parse_box(o, file);
      obj.models = o.value("models", std::vector<std::string>());
      obj.heading = o.value("heading", 0.0);
      const std::string at = "object " + std::to_string(obj.id);
      if (obj.cls.empty()) throw Error(file.string(), at + " has an empty class");
      if (!(std::abs(obj.heading) <= kMaxAngle)) throw Error(file.string(), at + ": heading is not a finite angle within 1e6");
      if (std::any_of(b.objects.begin(), b.objects.end(), [&](const Object& x) { return x.id == obj.id; }))
        throw Error(file.string(), at + " is listed twice (object ids are unique)");
      if (!b.find_region(obj.region))
        throw Error(file.string(), "object " + std::to_string(obj.id) + " names unknown region " +
                                       std::to_string(obj.region));
      b.objects.push_back(obj);
    }
  } catch (const json::exception& e) {
    throw Error(file.string(), "bad building.json: " + json_problem(e));
  }
}

}  // namespace

Building load_building(const fs::path& dir_in, bool load_mesh, std::shared_ptr<TextureStore> textures) {
  fs::path dir = dir_in;
  if (dir.filename().empty()) dir = dir.parent_path();  // tolerate a trailing slash
  Building b;
  b.id = dir.filename().string();
  b.nav = load_nav_graph(dir, b.id);
  const fs::path bj = dir / "building.json";
  if (fs::exists(bj)) {
    read_building_json(b, bj);
    // a viewpoint labelled with a region building.json lacks would count as a room of its own
    for (const Viewpoint& v : b.nav.viewpoints) {
      if (v.region_index < 0) continue;
      const Region* r = b.find_region(v.region_index);
      if (!r)
        throw Error((dir / "vp2room_label.json").string(), "viewpoint " + v.id + ": region_index " +
                                                               std::to_string(v.region_index) + " is not a region of building.json");
      if (r->code != v.region_code)
        throw Error((dir / "vp2room_label.json").string(), "viewpoint " + v.id + ": region_label '" + std::string(1, v.region_code) +
                                                               "' is not region " + std::to_string(r->index) + "'s code '" +
                                                               std::string(1, r->code) + "' in building.json");
    }
    const fs::path glb = dir / "mesh.glb";
    if (!fs::exists(glb)) throw Error(glb.string(), "missing mesh (building.json names a mesh building)");
    if (load_mesh) {
      b.mesh = read_mesh_glb(glb);
      b.mesh->textures = std::move(textures);
    }
  }
  return b;
}

fs::path make_temp_dir_for(const fs::path& final_dir) { return toponav::make_temp_dir_beside(final_dir); }

void commit_dir(const fs::path& tmp_dir, const fs::path& final_dir) { toponav::replace_atomically(tmp_dir, final_dir); }

std::vector<fs::path> list_building_folders(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw Error(dir.string(), "not a folder of buildings");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name[0] != '.' && e.is_directory() && fs::exists(e.path() / "connectivity.json")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw Error(dir.string(), "holds no building folders");
  return out;
}

void refuse_shared_buildings(const std::vector<fs::path>& a, const std::string& a_flag, const std::vector<fs::path>& b,
                             const std::string& b_flag) {
  for (const fs::path& x : b)
    for (const fs::path& y : a)
      if (x.filename() == y.filename())
        throw Error(b_flag, "building " + x.filename().string() + " is also in " + a_flag + " (" + y.string() +
                                "); the held-out buildings must be others");
}

void write_building(const Building& b, const fs::path& dir) {
  toponav::StagingDir staging(dir);
  write_nav_files(b, staging.path());
  if (b.has_geometry()) {
    write_building_json(b, staging.path() / "building.json");
    write_mesh_glb(*b.mesh, staging.path() / "mesh.glb");
  }
  staging.commit();
}

}  // namespace toponav::sim
