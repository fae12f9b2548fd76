#include "engine/episode_generator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/instruction.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "sim/object_visibility.h"
#include "sim/region_codes.h"
#include "sim/rng.h"

namespace toponav::engine {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxDraws = 100;  // redraws of (building, start, goal) before giving up on episode k

const char* task_name(Task t) { return t == Task::kArea ? "area" : "object"; }

// A goal type an instruction can name: junk ('Z') and unlabelled viewpoints are never goals.
bool nameable(char code) { return code != 0 && code != 'Z' && !room_synonyms(code).empty(); }

std::vector<int> path_from(const DistanceField& f, int start) {
  std::vector<int> path;
  for (int v = start; v >= 0; v = f.next_hop[v]) {
    path.push_back(v);
    if (f.distance[v] == 0.0) break;
  }
  return path;
}

std::vector<int> start_viewpoints(const sim::NavGraph& g) {
  std::vector<int> out;
  for (int i = 0; i < g.size(); ++i) {
    const sim::Viewpoint& v = g.viewpoints[i];
    if (v.included && v.region_index >= 0 && nameable(v.region_code)) out.push_back(i);
  }
  return out;
}

void add_room_goals(EpisodeSite& s) {
  for (const sim::RegionCode& rc : sim::kRegionCodes) {
    if (!nameable(rc.code)) continue;
    const std::vector<int> targets = viewpoints_of_type(s.nav, rc.code);
    if (targets.empty()) continue;
    EpisodeSite::Goal g;
    g.code = rc.code;
    g.field = distance_field(s.nav, targets);
    s.goals.push_back(std::move(g));
  }
}

void add_object_goals(EpisodeSite& s, const sim::Building& b) {
  const std::vector<std::vector<int>> visible = sim::visible_objects(b);
  std::vector<const sim::Object*> objects;
  for (const sim::Object& o : b.objects) objects.push_back(&o);
  std::sort(objects.begin(), objects.end(), [](const sim::Object* x, const sim::Object* y) { return x->id < y->id; });
  for (const sim::Object* o : objects) {
    const char code = b.region_code(o->region);
    if (!nameable(code) || object_synonyms(o->cls).empty()) continue;
    const std::vector<int> success = object_success_viewpoints(s.nav, sim::viewpoints_seeing(visible, o->id));
    if (success.empty()) continue;
    EpisodeSite::Goal g;
    g.code = code;
    g.object_id = o->id;
    g.object_class = o->cls;
    g.field = distance_field(s.nav, success);
    s.goals.push_back(std::move(g));
  }
}

// 1–3 different instructions for the goal; each from its own seed so that adding a template
// later changes only the wording, never the episode.
std::vector<std::string> instructions_for(const EpisodeSite::Goal& goal, const std::string& key, sim::Rng& rng) {
  const int n = rng.range(1, 3);
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    for (int attempt = 0; attempt < 8; ++attempt) {
      const uint64_t seed = sim::hash64(key + "/instruction/" + std::to_string(i) + "/" + std::to_string(attempt));
      std::string text = render_instruction(goal.code, goal.object_class, seed);
      if (std::find(out.begin(), out.end(), text) == out.end()) {
        out.push_back(std::move(text));
        break;
      }
    }
  }
  return out;
}

}  // namespace

std::vector<int> object_success_viewpoints(const sim::NavGraph& g, const std::vector<int>& seeing, double radius) {
  std::vector<int> out;
  for (int i = 0; i < g.size(); ++i) {
    if (!g.viewpoints[i].included) continue;
    for (int s : seeing) {
      if (s < 0 || s >= g.size()) continue;
      if ((g.viewpoints[i].position - g.viewpoints[s].position).norm() <= radius) {
        out.push_back(i);
        break;
      }
    }
  }
  return out;
}

EpisodeSite make_episode_site(const sim::Building& b, Task task) {
  if (task == Task::kObject && !b.has_geometry())
    throw sim::Error(b.id, "graph-only building: object episodes need its geometry (building.json, mesh.glb)");
  EpisodeSite s;
  s.id = b.id;
  s.nav = b.nav;
  s.starts = start_viewpoints(s.nav);
  if (task == Task::kArea)
    add_room_goals(s);
  else
    add_object_goals(s, b);
  return s;
}

Episode generate_episode(const std::vector<EpisodeSite>& sites, Task task, uint64_t seed, int k) {
  std::vector<const EpisodeSite*> usable;
  for (const EpisodeSite& s : sites)
    if (!s.goals.empty() && !s.starts.empty()) usable.push_back(&s);
  if (usable.empty())
    throw sim::Error("episodes", std::string("no building offers ") + task_name(task) + " goals" +
                                     (task == Task::kObject ? " (no object is seen from a viewpoint)" : ""));

  const std::string key = std::string("toponav/episodes/") + task_name(task) + "/" + std::to_string(seed) + "/" + std::to_string(k);
  sim::Rng rng(sim::hash64(key));
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    const EpisodeSite& site = *usable[rng.range(0, static_cast<int>(usable.size()) - 1)];
    const EpisodeSite::Goal* goal = nullptr;
    int start = -1;
    if (task == Task::kArea) {
      // Start first, then a goal type other than the start's that the start can reach.
      start = site.starts[rng.range(0, static_cast<int>(site.starts.size()) - 1)];
      const char here = site.nav.viewpoints[start].region_code;
      std::vector<const EpisodeSite::Goal*> options;
      for (const auto& g : site.goals)
        if (g.code != here && g.field.distance[start] != kUnreachable) options.push_back(&g);
      if (options.empty()) continue;
      goal = options[rng.range(0, static_cast<int>(options.size()) - 1)];
    } else {
      // Target first, then a start outside its room type and outside its success locations.
      goal = &site.goals[rng.range(0, static_cast<int>(site.goals.size()) - 1)];
      std::vector<int> options;
      for (int s : site.starts) {
        const double d = goal->field.distance[s];
        if (site.nav.viewpoints[s].region_code != goal->code && d > 0.0 && d != kUnreachable) options.push_back(s);
      }
      if (options.empty()) continue;
      start = options[rng.range(0, static_cast<int>(options.size()) - 1)];
    }

    Episode e;
    e.scan = site.id;
    e.path_id = std::to_string(k);
    e.path_id_is_number = true;
    for (int v : path_from(goal->field, start)) e.path.push_back(site.nav.viewpoints[v].id);
    e.heading = rng.uniform(0.0, 2.0 * std::numbers::pi);
    if (e.heading >= 2.0 * std::numbers::pi) e.heading = 0.0;
    e.goal_region_label = goal->code;
    if (goal->object_id >= 0) {
      e.obj_id = goal->object_id;
      e.goal_object_class = goal->object_class;
    }
    e.instructions = instructions_for(*goal, key, rng);
    return e;
  }
  throw sim::Error("episodes", "episode " + std::to_string(k) + ": no start and goal found in " +
                                   std::to_string(kMaxDraws) + " draws (buildings with one room type only?)");
}

std::vector<Episode> generate_episodes(const std::vector<EpisodeSite>& sites, Task task, uint64_t seed, int count,
                                       const EpisodeProgressFn& progress) {
  std::vector<Episode> out;
  out.reserve(count);
  for (int k = 0; k < count; ++k) {
    out.push_back(generate_episode(sites, task, seed, k));
    if (progress && ((k + 1) % 1000 == 0 || k + 1 == count))
      progress(std::to_string(k + 1) + "/" + std::to_string(count) + " episodes");
  }
  return out;
}

std::vector<EpisodeSite> load_episode_sites(const fs::path& dir, Task task, const EpisodeProgressFn& progress) {
  const std::vector<fs::path> folders = sim::list_building_folders(dir);
  std::vector<EpisodeSite> sites;
  for (size_t i = 0; i < folders.size(); ++i) {
    if (progress) progress("building " + std::to_string(i + 1) + "/" + std::to_string(folders.size()) + " " + folders[i].filename().string());
    const sim::Building b = sim::load_building(folders[i], /*load_mesh=*/task == Task::kObject);
    if (task == Task::kObject && !b.has_geometry())
      throw sim::Error(folders[i].string(), "graph-only building: object episodes need its geometry (building.json, mesh.glb)");
    sites.push_back(make_episode_site(b, task));
  }
  return sites;
}

}  // namespace toponav::engine
