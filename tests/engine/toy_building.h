#pragma once
// A graph-only building built in code for engine tests: viewpoints on a line or grid with
// regions and codes, edges given explicitly.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/building.h"

namespace toponav::test {

struct ToyViewpoint {
  double x, y;
  int region;
  char code;
};

inline std::shared_ptr<const sim::Building> toy_building(const std::vector<ToyViewpoint>& vps,
                                                         const std::vector<std::pair<int, int>>& edges,
                                                         const std::string& id = "toy") {
  auto b = std::make_shared<sim::Building>();
  b->id = id;
  for (size_t i = 0; i < vps.size(); ++i) {
    sim::Viewpoint v;
    v.id = "vp" + std::to_string(i);
    v.position = {vps[i].x, vps[i].y, 1.5};
    v.region_index = vps[i].region;
    v.region_code = vps[i].code;
    b->nav.viewpoints.push_back(v);
  }
  b->nav.reset_matrices();
  for (auto [a, c] : edges) b->nav.unobstructed[a][c] = b->nav.unobstructed[c][a] = 1;
  return b;
}

}  // namespace toponav::test
