#include "sim/furniture/table.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "core/input_path.h"
#include "sim/error.h"
#include "sim/json_file.h"
#include "sim/region_codes.h"

namespace toponav::sim {
using nlohmann::json;

const FurnitureClass& FurnitureTable::get_class(const std::string& name) const {
  const auto it = classes.find(name);
  if (it == classes.end()) throw Error("furniture table", "unknown class '" + name + "'");
  return it->second;
}

const RoomProgram& FurnitureTable::room(char code) const {
  static const RoomProgram empty;
  const auto it = rooms.find(code);
  return it == rooms.end() ? empty : it->second;
}

std::vector<std::string> FurnitureTable::model_ids() const {
  std::set<std::string> ids;
  for (const auto& [name, c] : classes)
    for (const auto* list : {&c.variants, &c.fallback})
      for (const auto& v : *list) ids.insert(v.begin(), v.end());
  return {ids.begin(), ids.end()};
}

FurnitureTable load_furniture_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string(), "cannot open (" + toponav::open_failure(file) + ")");
  FurnitureTable t;
  try {
    const json root = json::parse(in);
    if (root.value("version", 0) != 1) throw Error(file.string(), "unsupported version (expected 1)");
    for (const auto& [name, c] : root.at("classes").items()) {
      FurnitureClass fc;
      fc.name = name;
      fc.against_wall = c.value("against_wall", true);
      const json& box = c.at("box");
      if (!box.is_array() || box.size() != 3) throw Error(file.string(), name + ": box must hold 3 numbers");
      for (int k = 0; k < 3; ++k) {
        fc.box[k] = box[k].get<double>();
        if (!(fc.box[k] > 0)) throw Error(file.string(), name + ": box sizes must be > 0");
      }
      for (const char* key : {"models", "fallback"})
        for (const json& v : c.value(key, json::array())) {
          std::vector<std::string> parts;
          if (v.is_string()) parts.push_back(v.get<std::string>());
          else for (const json& p : v) parts.push_back(p.get<std::string>());
          if (parts.empty()) throw Error(file.string(), name + ": an empty model list");
          (std::string(key) == "models" ? fc.variants : fc.fallback).push_back(parts);
        }
      t.classes[name] = fc;
    }
    for (const auto& [code, r] : root.at("rooms").items()) {
      if (!region_code_index(code)) throw Error(file.string(), "unknown room code '" + code + "'");
      RoomProgram p;
      p.required = r.value("required", std::vector<std::string>());
      p.optional = r.value("optional", std::vector<std::string>());
      if (r.contains("minimum")) {
        p.minimum = r["minimum"].get<std::vector<std::vector<std::string>>>();
      } else {
        for (const std::string& cls : p.required) p.minimum.push_back({cls});
      }
      std::vector<std::string> named = p.required;
      named.insert(named.end(), p.optional.begin(), p.optional.end());
      for (const auto& group : p.minimum) {
        if (group.empty()) throw Error(file.string(), "room '" + code + "': an empty minimum group");
        named.insert(named.end(), group.begin(), group.end());
      }
      for (const std::string& cls : named)
        if (!t.classes.count(cls)) throw Error(file.string(), "room '" + code + "' names unknown class '" + cls + "'");
      t.rooms[code[0]] = p;
    }
  } catch (const json::exception& e) {
    throw Error(file.string(), "bad furniture table: " + json_problem(e));
  }
  return t;
}

}  // namespace toponav::sim
