// toponav demo: the README's main job on the embedded default world — the default agent on a
// default episode, printed step by step, with its trace, a map of its path and panoramas.
// (The debugger window replaces the printout when the ui lands.)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/debugger/episode_video.h"
#include "core/interrupt.h"
#include "app/commands.h"
#include "ui/image_output.h"
#include "app/learned_models.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "engine/agent.h"
#include "engine/metrics.h"
#include "engine/trace.h"
#include "sim/building_io.h"
#include "sim/procgen/generator.h"
#include "sim/render/panorama_renderer.h"
#include "sim/region_codes.h"
#include "ui/top_down_map.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

bool has_buildings(const fs::path& dir) {
  if (!fs::is_directory(dir)) return false;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "connectivity.json")) return true;
  return false;
}

std::string type_name(char code) { return code ? std::string(sim::region_code_name(code)) : "none"; }

/// The top three classes of a distribution, "kitchen 0.71, dining room 0.12, ...".
std::string top3(const engine::ClassDistribution& p) {
  std::vector<int> idx(p.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::partial_sort(idx.begin(), idx.begin() + 3, idx.end(), [&](int a, int b) { return p[a] > p[b]; });
  std::string s;
  char buf[64];
  for (int k = 0; k < 3; ++k) {
    if (p[idx[k]] < 0.005) break;
    std::snprintf(buf, sizeof buf, "%s%s %.2f", k ? ", " : "", std::string(sim::kRegionCodes[idx[k]].name).c_str(), p[idx[k]]);
    s += buf;
  }
  return s;
}

std::string file_text(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Whether the first building of the default test split in `test_dir` is what this build
/// generates (its building.json and connectivity.json, byte for byte): sets made by an older
/// generator or furniture table are reused silently otherwise. Costs one generation (~0.2 s).
bool test_set_is_current(const fs::path& test_dir, const sim::FurnitureLibrary& furniture) {
  const sim::Building b = sim::generate_building("test", 0, 0, furniture);
  const fs::path tmp = sim::make_temp_dir_for(test_dir / ".current");
  sim::write_building(b, tmp);
  bool same = true;
  for (const char* f : {"building.json", "connectivity.json"})
    same = same && file_text(tmp / f) == file_text(test_dir / b.id / f);
  fs::remove_all(tmp);
  toponav::forget_temp_path(tmp);
  return same;
}

}  // namespace

int cmd_demo(const DemoArgs& a) {
  // The demo keeps its building sets, episodes and runs in these three folders and reuses them.
  using toponav::OutputEntry;
  using toponav::OutputKind;
  // demo/<instr_id>/: what the demo writes, and what the README's main job renders beside it
  const toponav::OutputLayout episode_layout{OutputEntry::file("trace.json", OutputKind::kTrace),
                                             OutputEntry::file("*.png", OutputKind::kPng),
                                             OutputEntry::folder_of("frames", {kFrameFile}),
                                             OutputEntry::file("episode.mp4", OutputKind::kMp4)};
  const toponav::OutputLayout layout{
      OutputEntry::folder_of("buildings", {OutputEntry::folder_of("*", {sim::kBuildingFolderEntry})}),  // train/, val/, test/
      OutputEntry::folder_of("episodes", {OutputEntry::file("*.json", OutputKind::kJson)}),
      OutputEntry::folder_of("demo", {OutputEntry::folder_of("*", episode_layout)})};
  // The root is checked, not claimed: what the demo writes is claimed part by part (gen's and
  // episodes' own --out, demo/<id>/ below), and the sets it only reuses are read like any input,
  // so an eval on out/buildings/test may run beside it.
  const fs::path root = toponav::check_output_root(a.out, layout, a.force);
  toponav::allow_reading_output(root);  // the sets it makes below it are what it reads next
  const fs::path buildings = root / "buildings";
  // each set is committed whole as it finishes, and a later demo reuses it
  const toponav::InterruptNote note("the building sets, episodes and demo files finished so far are kept (the next demo reuses or replaces them)");
  for (const char* split : {"train", "val", "test"}) {
    if (has_buildings(buildings / split)) continue;
    GenArgs g;
    g.split = split;
    g.seed = 0;
    g.out = (buildings / split).string();
    cmd_gen(g);
  }
  if (!test_set_is_current(buildings / "test", *load_furniture_library()))
    std::fprintf(stderr,
                 "demo: warning: %s was made by another version of the generator or its furniture table (its first "
                 "building differs from what this build generates); delete %s and %s to regenerate\n",
                 (buildings / "test").c_str(), buildings.c_str(), (root / "episodes").c_str());
  const fs::path episodes_file = root / "episodes" / "test_area.json";
  if (!fs::exists(episodes_file)) {
    fs::create_directories(episodes_file.parent_path());
    EpisodesArgs e;
    e.buildings = (buildings / "test").string();
    e.task = "area";
    e.count = 100;
    e.seed = 0;
    e.out = episodes_file.string();
    cmd_episodes(e);
  }
  const std::vector<engine::Episode> episodes = engine::load_episodes(episodes_file);
  const engine::Episode& ep = episodes.front();
  auto building = std::make_shared<const sim::Building>(sim::load_building(buildings / "test" / ep.scan, true, furniture_textures()));

  // The default agent: every slot on, unstarred (learned perception, the CGGN graph predictor).
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse("G,P,M");
  const engine::AgentModules modules = shipped_modules(cfg.spec);
  const sim::Simulator world(building, engine::agent_simulator_config(cfg.spec, modules));
  engine::Agent agent(world, engine::GroundTruth::of(world), ep, 0, cfg, modules);

  std::printf("episode    %s in building %s: \"%s\" (goal: %s)\n", agent.instr_id().c_str(), ep.scan.c_str(),
              ep.instructions.front().c_str(), type_name(agent.goal()).c_str());
  std::printf("agent      %s (perception: %s; prediction: %s)\n", cfg.spec.str().c_str(),
              modules.perception_name().c_str(), modules.predictor_name().c_str());
  engine::Trace trace = engine::trace_header(buildings / "test", ep, 0, cfg, modules.slot_names(cfg.spec));
  while (!agent.done()) {
    const engine::StepRecord r = agent.step();
    const std::string action = r.stopped() ? "STOP" : "-> " + r.chosen_viewpoint().substr(0, 8);
    const std::string teacher = r.teacher.empty() ? "STOP" : r.teacher.substr(0, 8);
    std::printf("step %2d    at %.8s in %-12s | sees %-45s | room %zu of %zu | subgoal %-12s | %s (teacher %s)\n",
                r.step, r.viewpoint.c_str(), type_name(r.truth.type).c_str(), top3(r.perception).c_str(),
                static_cast<size_t>(r.room + 1), r.graph.rooms.size(),
                r.prediction.empty() ? "-" : type_name(engine::argmax_code(r.prediction.subgoal())).c_str(),
                action.c_str(), teacher.c_str());
    trace.steps.push_back(r);
  }
  engine::EpisodeRun run;
  run.instr_id = agent.instr_id();
  run.trajectory = agent.trajectory();
  run.stopped = agent.stopped();
  const engine::Outcome o = engine::score_episode(*building, ep, run);
  std::string tags;
  for (const auto& t : o.tags) tags += " " + t;
  std::printf("outcome    %s: %s in %s after %d steps, %.1f m (shortest %.1f m)%s\n", o.success ? "success" : "failure",
              o.stopped ? "stopped" : "ran out of steps", type_name(o.stop_type).c_str(), o.steps, o.path_length,
              o.shortest_to_goal, tags.empty() ? "" : (", tags:" + tags).c_str());

  const fs::path out = toponav::check_output_folder(root / "demo" / agent.instr_id(), episode_layout, a.force);
  fs::create_directories(out);
  toponav::lock_claimed_output(out);
  engine::record_result(trace, agent);
  engine::save_trace(trace, out / "trace.json");
  std::printf("trace      %s\n", (out / "trace.json").c_str());

  // The map with the path drawn over it (the debugger's map panel will do this properly).
  ui::TopDownMap map = ui::draw_top_down_map(*building);
  for (const ui::MapPanel& p : map.panels)
    for (size_t i = 1; i < agent.trajectory().size(); ++i) {
      const auto& va = building->nav.viewpoints[agent.trajectory()[i - 1]];
      const auto& vb = building->nav.viewpoints[agent.trajectory()[i]];
      if (std::find(p.viewpoints.begin(), p.viewpoints.end(), agent.trajectory()[i]) == p.viewpoints.end()) continue;
      cv::line(map.image, p.to_pixel(va.position), p.to_pixel(vb.position), cv::Scalar(20, 20, 220), 3, cv::LINE_AA);
    }
  ui::write_png_atomically(map.image, out / "map.png");
  std::printf("map        %s (the agent's path in red)\n", (out / "map.png").c_str());
  if (building->has_geometry()) {
    const sim::PanoramaRenderer renderer(*building);
    const auto& start = building->nav.viewpoints[agent.trajectory().front()];
    const auto& end = building->nav.viewpoints[agent.trajectory().back()];
    ui::write_png_atomically(ui::rgb_image(renderer.render_panorama(start.position.cast<float>(), ep.heading, 1024, 512)),
                         out / "pano_start.png");
    ui::write_png_atomically(ui::rgb_image(renderer.render_panorama(end.position.cast<float>(), agent.headings().back(), 1024, 512)),
                         out / "pano_end.png");
    std::printf("panoramas  %s, %s\n", (out / "pano_start.png").c_str(), (out / "pano_end.png").c_str());
  }
  std::printf("buildings  %s/{train,val,test}, episodes %s\n", buildings.c_str(), episodes_file.c_str());
  return 0;
}

}  // namespace toponav::app
