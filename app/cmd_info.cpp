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
    std::printf("%s\n", j.dump(1).c_str());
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
  return 0;
}

}  // namespace toponav::app
