#include "sim/json_file.h"
#include "sim/room_graph_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/region_codes.h"

namespace toponav::sim {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kFormat = "toponav-layout-stats";

std::string code_key(char c) { return std::string(1, c ? c : '?'); }

int code_rank(char c) {
  auto i = region_code_index(c);
  return i ? *i : kNumRegionCodes + static_cast<unsigned char>(c);
}

double share_pct(const CountMap& m, const std::string& key, int64_t total) {
  auto it = m.find(key);
  return it == m.end() || total <= 0 ? 0.0 : 100.0 * static_cast<double>(it->second) / total;
}

int64_t sum(const CountMap& m) {
  int64_t s = 0;
  for (const auto& [k, v] : m) s += v;
  return s;
}

double rel_diff(double generated, double reference) {
  if (reference == 0.0) return generated == 0.0 ? 0.0 : std::nan("");
  return (generated - reference) / reference;
}

json counts_json(const CountMap& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[k] = v;
  return j;
}

json histogram_json(const std::map<int, int64_t>& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[std::to_string(k)] = v;
  return j;
}

json stats_json(const LayoutStats& s) {
  json j = json::object();
  j["format"] = kFormat;
  j["version"] = kLayoutStatsVersion;
  j["source"] = s.source;
  j["buildings"] = s.buildings;
  j["rooms"] = s.rooms;
  j["edges"] = s.edges;
  j["mean_rooms"] = s.mean_rooms();    // derived, for readers; ignored on load
  j["mean_degree"] = s.mean_degree();  // derived, for readers; ignored on load
  j["type_counts"] = counts_json(s.type_counts);
  j["pair_counts"] = counts_json(s.pair_counts);
  j["rooms_histogram"] = histogram_json(s.rooms_histogram);
  j["degree_histogram"] = histogram_json(s.degree_histogram);
  return j;
}

int64_t count_value(const json& v, const fs::path& file, const std::string& what) {
  if (!v.is_number_integer() || v.get<int64_t>() < 0)
    throw Error(file.string(), what + " must be a non-negative integer");
  return v.get<int64_t>();
}

CountMap parse_counts(const json& j, const fs::path& file, const std::string& what) {
  if (!j.is_object()) throw Error(file.string(), what + " must be an object");
  CountMap m;
  for (const auto& [k, v] : j.items()) m[k] = count_value(v, file, what + "." + k);
  return m;
}

std::map<int, int64_t> parse_histogram(const json& j, const fs::path& file, const std::string& what) {
  std::map<int, int64_t> m;
  for (const auto& [k, v] : parse_counts(j, file, what)) {
    int key = 0;
    try {
      size_t used = 0;
      key = std::stoi(k, &used);
      if (used != k.size() || key < 0) throw std::invalid_argument(k);
    } catch (const std::exception&) {
      throw Error(file.string(), what + ": key \"" + k + "\" is not a non-negative integer");
    }
    m[key] = v;
  }
  return m;
}

std::string code_name(const std::string& key) {
  return key.size() == 1 ? std::string(region_code_name(key[0])) : std::string("unknown");
}

void append(std::string& out, const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  out += buf;
}

}  // namespace

std::string pair_key(char a, char b) {
  if (code_rank(b) < code_rank(a)) std::swap(a, b);
  return code_key(a) + "-" + code_key(b);
}

void LayoutStats::add(const RoomGraph& graph) {
  ++buildings;
  rooms += graph.size();
  edges += graph.num_edges();
  ++rooms_histogram[graph.size()];
  for (int i = 0; i < graph.size(); ++i) {
    ++type_counts[code_key(graph.node(i).code)];
    ++degree_histogram[graph.degree(i)];
  }
  for (const auto& [u, v] : graph.edges()) ++pair_counts[pair_key(graph.node(u).code, graph.node(v).code)];
}

double LayoutStats::mean_rooms() const {
  return buildings ? static_cast<double>(rooms) / static_cast<double>(buildings) : 0.0;
}

double LayoutStats::mean_degree() const {
  return rooms ? 2.0 * static_cast<double>(edges) / static_cast<double>(rooms) : 0.0;
}

double total_variation(const CountMap& a, const CountMap& b) {
  const double sa = static_cast<double>(sum(a)), sb = static_cast<double>(sum(b));
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  double tv = 0.0;
  for (const std::string& k : keys) {
    const double p = a.count(k) && sa > 0 ? a.at(k) / sa : 0.0;
    const double q = b.count(k) && sb > 0 ? b.at(k) / sb : 0.0;
    tv += std::abs(p - q);
  }
  if ((sa > 0) != (sb > 0)) return 1.0;
  return 0.5 * tv;
}

void save_layout_stats(const LayoutStats& stats, const fs::path& file) {
  write_text_atomically(file, stats_json(stats).dump(1) + "\n");
}

LayoutStats load_layout_stats(const fs::path& file) {
  const json j = read_json_file(file);
  if (!j.is_object() || j.value("format", std::string()) != kFormat)
    throw Error(file.string(), std::string("not a ") + kFormat + " file");
  if (j.value("version", 0) != kLayoutStatsVersion)
    throw Error(file.string(), "unsupported version (expected " + std::to_string(kLayoutStatsVersion) + ")");
  for (const char* key : {"buildings", "rooms", "edges", "type_counts", "pair_counts",
                          "rooms_histogram", "degree_histogram"})
    if (!j.contains(key)) throw Error(file.string(), std::string("lacks ") + key);
  LayoutStats s;
  s.source = j.value("source", std::string());
  s.buildings = count_value(j["buildings"], file, "buildings");
  s.rooms = count_value(j["rooms"], file, "rooms");
  s.edges = count_value(j["edges"], file, "edges");
  s.type_counts = parse_counts(j["type_counts"], file, "type_counts");
  s.pair_counts = parse_counts(j["pair_counts"], file, "pair_counts");
  s.rooms_histogram = parse_histogram(j["rooms_histogram"], file, "rooms_histogram");
  s.degree_histogram = parse_histogram(j["degree_histogram"], file, "degree_histogram");
  if (sum(s.type_counts) != s.rooms) throw Error(file.string(), "type_counts do not sum to rooms");
  if (sum(s.pair_counts) != s.edges) throw Error(file.string(), "pair_counts do not sum to edges");
  return s;
}

LayoutStats stats_of_buildings(const fs::path& dir, const ProgressFn& progress) {
  const std::vector<fs::path> folders = list_building_folders(dir);
  LayoutStats stats;
  stats.source = "buildings in " + dir.string();
  for (size_t k = 0; k < folders.size(); ++k) {
    const std::string id = folders[k].filename().string();
    if (progress) progress("building " + std::to_string(k + 1) + "/" + std::to_string(folders.size()) + ": " + id);
    stats.add(RoomGraph(load_nav_graph(folders[k], id)));
  }
  return stats;
}

LayoutStats mp3d_reference_stats(const fs::path& mp3d_dir, const ProgressFn& progress) {
  const std::vector<std::string> scans = read_scan_list(mp3d_dir / "scenes_train.txt");
  const Mp3dSource source(mp3d_dir / "connectivity", mp3d_dir / "vp2room_label.trainval.json");
  LayoutStats stats;
  stats.source = "Matterport3D train scans (scenes_train.txt), room graphs by the DESIGN.md rule";
  for (size_t k = 0; k < scans.size(); ++k) {
    if (progress)
      progress("scan " + std::to_string(k + 1) + "/" + std::to_string(scans.size()) + ": " + scans[k]);
    stats.add(RoomGraph(source.read_scan(scans[k])));
  }
  return stats;
}

LayoutComparison compare_layouts(const LayoutStats& generated, const LayoutStats& reference) {
  LayoutComparison c;
  c.generated = generated;
  c.reference = reference;
  c.tv_types = total_variation(generated.type_counts, reference.type_counts);
  c.tv_pairs = total_variation(generated.pair_counts, reference.pair_counts);
  c.rooms_rel_diff = rel_diff(generated.mean_rooms(), reference.mean_rooms());
  c.degree_rel_diff = rel_diff(generated.mean_degree(), reference.mean_degree());

  auto rows = [](const CountMap& g, int64_t gt, const CountMap& r, int64_t rt) {
    std::set<std::string> keys;
    for (const auto& [k, v] : g) keys.insert(k);
    for (const auto& [k, v] : r) keys.insert(k);
    std::vector<ShareRow> out;
    for (const std::string& k : keys) out.push_back({k, share_pct(g, k, gt), share_pct(r, k, rt)});
    return out;
  };
  c.types = rows(generated.type_counts, generated.rooms, reference.type_counts, reference.rooms);
  std::stable_sort(c.types.begin(), c.types.end(), [](const ShareRow& a, const ShareRow& b) {
    return a.reference_pct != b.reference_pct ? a.reference_pct > b.reference_pct
                                              : a.generated_pct > b.generated_pct;
  });
  c.pairs = rows(generated.pair_counts, generated.edges, reference.pair_counts, reference.edges);
  std::stable_sort(c.pairs.begin(), c.pairs.end(), [](const ShareRow& a, const ShareRow& b) {
    return std::max(a.generated_pct, a.reference_pct) > std::max(b.generated_pct, b.reference_pct);
  });
  return c;
}

std::string format_comparison(const LayoutComparison& c, int top_pairs) {
  const LayoutStats& g = c.generated;
  const LayoutStats& r = c.reference;
  std::string out;
  out += "generated: " + g.source + "\nreference: " + r.source + "\n\n";
  append(out, "%-26s %10s %10s %10s\n", "", "generated", "reference", "rel. diff");
  append(out, "%-26s %10lld %10lld\n", "buildings", static_cast<long long>(g.buildings),
         static_cast<long long>(r.buildings));
  append(out, "%-26s %10lld %10lld\n", "rooms", static_cast<long long>(g.rooms),
         static_cast<long long>(r.rooms));
  append(out, "%-26s %10lld %10lld\n", "room-graph edges", static_cast<long long>(g.edges),
         static_cast<long long>(r.edges));
  append(out, "%-26s %10.2f %10.2f %+9.1f%%\n", "mean rooms per building", g.mean_rooms(),
         r.mean_rooms(), 100.0 * c.rooms_rel_diff);
  append(out, "%-26s %10.3f %10.3f %+9.1f%%\n", "mean degree", g.mean_degree(), r.mean_degree(),
         100.0 * c.degree_rel_diff);
  append(out, "\ntotal variation: room types %.3f, adjacent type pairs %.3f\n", c.tv_types, c.tv_pairs);

  append(out, "\n%-22s %10s %10s\n", "room type (% of rooms)", "generated", "reference");
  for (const ShareRow& row : c.types)
    append(out, "  %-2s %-17s %10.1f %10.1f\n", row.key.c_str(), code_name(row.key).c_str(),
           row.generated_pct, row.reference_pct);

  append(out, "\n%-22s %10s %10s\n", "type pair (% of edges)", "generated", "reference");
  const size_t shown = std::min(c.pairs.size(), static_cast<size_t>(std::max(top_pairs, 0)));
  for (size_t i = 0; i < shown; ++i) {
    const ShareRow& row = c.pairs[i];
    std::string names = row.key;
    if (row.key.size() == 3)
      names += std::string(" ") + std::string(region_code_name(row.key[0])) + " / " +
               std::string(region_code_name(row.key[2]));
    append(out, "  %-37s %10.1f %10.1f\n", names.c_str(), row.generated_pct, row.reference_pct);
  }
  if (shown < c.pairs.size()) append(out, "  (%zu more pairs)\n", c.pairs.size() - shown);
  return out;
}

void save_comparison_json(const LayoutComparison& c, const fs::path& file) {
  auto rows = [](const std::vector<ShareRow>& list) {
    json j = json::object();
    for (const ShareRow& row : list)
      j[row.key] = {{"generated_pct", row.generated_pct}, {"reference_pct", row.reference_pct}};
    return j;
  };
  auto means = [](double g, double r, double d) {
    return json{{"generated", g}, {"reference", r}, {"relative_difference", d}};
  };
  json j = json::object();
  j["tv_types"] = c.tv_types;
  j["tv_pairs"] = c.tv_pairs;
  j["mean_rooms"] = means(c.generated.mean_rooms(), c.reference.mean_rooms(), c.rooms_rel_diff);
  j["mean_degree"] = means(c.generated.mean_degree(), c.reference.mean_degree(), c.degree_rel_diff);
  j["types"] = rows(c.types);
  j["pairs"] = rows(c.pairs);
  j["generated"] = stats_json(c.generated);
  j["reference"] = stats_json(c.reference);
  write_text_atomically(file, j.dump(1) + "\n");
}

}  // namespace toponav::sim
