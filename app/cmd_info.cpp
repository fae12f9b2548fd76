// toponav info: a building directory in a few lines (or JSON).
#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <queue>

#include "app/commands.h"
#include "sim/building_io.h"
#include "sim/region_codes.h"

namespace toponav::app {

int cmd_info(const InfoArgs& a) {
  const sim::Building b = sim::load_building(a.building);
  const sim::NavGraph& g = b.nav;
  int included = 0, edges = 0;
  std::vector<double> lengths;
  for (int i = 0; i < g.size(); ++i) {
    included += g.viewpoints[i].included;
    for (int j : g.neighbours(i))
      if (j > i) {
        ++edges;
        lengths.push_back((g.viewpoints[i].position - g.viewpoints[j].position).norm());
      }
  }
  std::sort(lengths.begin(), lengths.end());
  const double median = lengths.empty() ? 0.0 : lengths[lengths.size() / 2];
  // connected components over included viewpoints
  std::vector<int> comp(g.size(), -1);
  int components = 0;
  for (int s = 0; s < g.size(); ++s) {
    if (comp[s] >= 0 || !g.viewpoints[s].included) continue;
    std::queue<int> q;
    q.push(s);
    comp[s] = components;
    while (!q.empty()) {
      const int u = q.front();
      q.pop();
      for (int v : g.neighbours(u))
        if (comp[v] < 0) comp[v] = components, q.push(v);
    }
    ++components;
  }
  std::map<int, char> regions;  // labelled regions (from viewpoints)
  for (const auto& v : g.viewpoints)
    if (v.region_index >= 0) regions[v.region_index] = v.region_code;
  std::map<char, int> per_code;
  for (const auto& [idx, code] : regions) per_code[code]++;

  auto floor_of = [&](const sim::Viewpoint& v) {
    for (const sim::Region& r : b.regions)
      if (r.index == v.region_index) return r.floor;
    return -1;
  };
  if (a.json) {
    nlohmann::json j = {{"id", b.id},
                        {"viewpoints", g.size()},
                        {"included", included},
                        {"edges", edges},
                        {"median_edge_m", median},
                        {"components", components},
                        {"regions", regions.size()},
                        {"floors", b.floors.size()},
                        {"objects", b.objects.size()},
                        {"has_geometry", b.has_geometry()},
                        {"triangles", b.has_geometry() ? b.mesh->num_triangles() : 0}};
    nlohmann::json codes = nlohmann::json::object();
    for (const auto& [c, n] : per_code) codes[std::string(1, c)] = n;
    j["regions_per_code"] = codes;
    if (a.viewpoints) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& v : g.viewpoints)
        list.push_back({{"id", v.id},
                        {"region", v.region_index},
                        {"code", v.region_code ? std::string(1, v.region_code) : std::string("-")},
                        {"floor", floor_of(v)},
                        {"included", v.included},
                        {"position", {v.position.x(), v.position.y(), v.position.z()}}});
      j["viewpoint_list"] = std::move(list);
    }
    std::printf("%s\n", j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return 0;
  }
  std::printf("building      %s (%s)\n", b.id.c_str(), b.has_geometry() ? "mesh" : "graph-only");
  std::printf("viewpoints    %d (%d included), %d edges, median edge %.2f m, %d component%s\n",
              g.size(), included, edges, median, components, components == 1 ? "" : "s");
  std::printf("regions       %zu labelled:", regions.size());
  for (const auto& [c, n] : per_code)
    std::printf(" %c(%s)=%d", c, std::string(sim::region_code_name(c)).c_str(), n);
  std::printf("\n");
  if (b.has_geometry())
    std::printf("geometry      %zu floors, %zu objects, %zu triangles\n", b.floors.size(),
                b.objects.size(), b.mesh->num_triangles());
  if (!a.viewpoints) {
    if (g.size() > 0)
      std::printf("viewpoint ids e.g. %s (%s); all of them: toponav info %s --viewpoints\n", g.viewpoints[0].id.c_str(),
                  std::string(sim::region_code_name(g.viewpoints[0].region_code)).c_str(), a.building.c_str());
    return 0;
  }
  std::printf("\n%-34s %6s  %-16s %5s %8s  %s\n", "viewpoint", "region", "type", "floor", "included", "position (m)");
  for (const auto& v : g.viewpoints)
    std::printf("%-34s %6d  %-16s %5d %8s  %.2f %.2f %.2f\n", v.id.c_str(), v.region_index,
                (v.region_code ? std::string(1, v.region_code) + " " + std::string(sim::region_code_name(v.region_code))
                               : std::string("-")).c_str(),
                floor_of(v), v.included ? "yes" : "no", v.position.x(), v.position.y(), v.position.z());
  return 0;
}

}  // namespace toponav::app
