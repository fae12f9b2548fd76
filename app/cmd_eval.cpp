// toponav eval: an agent on episodes → results directory (DESIGN.md).
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "app/learned_models.h"
#include "app/resources.h"
#include "core/output_path.h"
#include "engine/evaluation.h"
#include "sim/error.h"

namespace toponav::app {

int cmd_eval(const EvalArgs& a) {
  const std::filesystem::path out = toponav::check_output_folder(a.out, engine::results_dir_layout(), a.force);
  engine::EvalConfig cfg;
  cfg.textures = furniture_textures();
  cfg.buildings = a.buildings;
  cfg.episodes = a.episodes;
  cfg.agent.spec = engine::AgentSpec::parse(a.agent);
  cfg.agent.max_steps = a.max_steps;
  cfg.agent.top_k = a.top_k;
  cfg.agent.seed = a.seed;
  cfg.threads = a.threads;
  cfg.out = out;
  cfg.force = a.force;
  cfg.predictor = predictor_for(cfg.agent.spec, a.predictor);
  cfg.learned = learned_perception_for(cfg.agent.spec);
  cfg.navigator = navigator_for(cfg.agent.spec, a.navigator);
  const bool tty = ::isatty(2);
  if (!a.quiet && tty)
    cfg.progress = [](int done, int total) {
      const int width = 30, filled = total ? done * width / total : width;
      std::fprintf(stderr, "\reval [%.*s%*s] %d/%d", filled, "##############################",
                   width - filled, "", done, total);
    };
  const engine::EvalSummary s = engine::run_eval(cfg);
  if (!a.quiet) {
    if (tty) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "eval: %d entries in %.2f s (%.0f/s), agent %s -> %s\n", s.entries, s.seconds,
                 s.seconds > 0 ? s.entries / s.seconds : 0.0, cfg.agent.spec.str().c_str(), out.c_str());
  }
  const engine::Metrics& m = s.metrics;
  std::printf("episodes %d  SR %.1f  OSR %.1f  SPL %.1f  SPL-nearest %.1f  nav-error %.2f m  wrong-room %.1f%%  wrong-room-stop %.1f%%\n",
              m.episodes, m.sr, m.osr, m.spl, m.spl_nearest, m.nav_error, m.wrong_room_rate, m.wrong_room_stop_rate);
  return 0;
}

}  // namespace toponav::app
