// toponav eval: an agent on episodes → results directory (DESIGN.md).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <tuple>

#include "app/commands.h"
#include "app/learned_models.h"
#include "app/progress.h"
#include "app/resources.h"
#include "core/interrupt.h"
#include "core/output_path.h"
#include "engine/eval_run.h"
#include "engine/evaluation.h"
#include "sim/error.h"

namespace toponav::app {

int cmd_eval(const EvalArgs& a) {
  toponav::stop_gracefully_on_signal();  // Ctrl-C: stop between episodes, keep the finished ones
  const std::filesystem::path out = toponav::check_output_folder(a.out, engine::results_dir_layout(), a.force);
  if (a.resume) toponav::allow_reading_output(out);  // the stopped run it continues
  engine::EvalConfig cfg;
  if (!a.shard.empty()) std::tie(cfg.shard, cfg.shards) = engine::parse_shard(a.shard);
  cfg.resume = a.resume;
  cfg.textures = furniture_textures();
  cfg.buildings = a.buildings;
  cfg.episodes = a.episodes;
  cfg.agent.spec = engine::AgentSpec::parse(a.agent);
  cfg.agent.max_steps = a.max_steps;
  cfg.agent.top_k = a.top_k;
  cfg.agent.view_evidence = a.view_evidence;
  cfg.agent.seed = a.seed;
  cfg.threads = a.threads;
  cfg.out = out;
  cfg.force = a.force;
  cfg.predictor = predictor_for(cfg.agent.spec, a.predictor);
  cfg.learned = learned_perception_for(cfg.agent.spec, static_cast<size_t>(a.cache_mb) << 20);
  cfg.navigator = navigator_for(cfg.agent.spec, a.navigator);
  Progress progress("eval", "entries", ::isatty(2));
  if (!a.quiet) cfg.progress = [&progress](int done, int total) { progress.update(done, total); };
  const engine::EvalSummary s = engine::run_eval(cfg);
  if (!a.quiet) {
    progress.finish();
    const int ran = s.entries - s.resumed;
    std::fprintf(stderr, "eval: %d entries in %.2f s (%.0f/s), agent %s -> %s\n", ran, s.seconds,
                 s.seconds > 0 ? ran / s.seconds : 0.0, cfg.agent.spec.str().c_str(), out.c_str());
    if (s.resumed > 0) std::fprintf(stderr, "eval: %d more entries kept from the stopped run\n", s.resumed);
  }
  const engine::Metrics& m = s.metrics;
  if (m.episodes == 0) {  // an empty shard (more shards than entries): "SR 0.0" would read as all failed
    std::printf("episodes 0: shard %s holds none of the entries, so nothing is scored (merge the shards for the run's figures)\n",
                a.shard.empty() ? "-" : a.shard.c_str());
    return 0;
  }
  std::printf("episodes %d  SR %.1f  OSR %.1f  SPL %.1f  SPL-nearest %.1f  nav-error %.2f m", m.episodes, m.sr, m.osr, m.spl,
              m.spl_nearest, m.nav_error);
  // With room goals every failure ends in a room of another type, so wrong-room is 100 % by
  // construction there; it says something only when object goals are among the entries.
  if (s.object_goal_entries > 0) std::printf("  RGS %.1f  RGSPL %.1f  wrong-room %.1f%%", m.rgs, m.rgspl, m.wrong_room_rate);
  std::printf("  wrong-room-stop %.1f%%\n", m.wrong_room_stop_rate);
  return 0;
}

int cmd_merge(const MergeArgs& a) {
  std::vector<std::filesystem::path> shards(a.shards.begin(), a.shards.end());
  const engine::Metrics m = engine::merge_results(shards, a.out, a.force);
  std::printf("merged %zu shards: episodes %d  SR %.1f  SPL %.1f -> %s\n", shards.size(), m.episodes, m.sr, m.spl,
              toponav::without_trailing_slash(a.out).c_str());
  return 0;
}

}  // namespace toponav::app
