// toponav render: the debugger's frames without a display (OSMesa). --trace writes one PNG per
// step (or only --step K) and optionally an H.264 MP4; --results writes one MP4 per episode whose
// outcome carries --filter's tag. Outputs appear atomically (temp dir / file, then rename).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/videoio.hpp>

#include "app/commands.h"
#include "app/resources.h"
#include "app/debugger/episode_video.h"
#include "ui/image_output.h"
#include "app/debugger/results_session.h"
#include "app/debugger/trace_frames.h"
#include "core/atomic_file.h"
#include "core/output_path.h"
#include "engine/results_io.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kVideoFps = 2.0;  //!< one frame per step, two steps per second of video

/// What each form writes into its --out: frames of one trace, or one video per episode.
/// Narrow on purpose: a folder of the user's own videos (any "*.mp4") is not toponav's to replace.
const toponav::OutputLayout kFramesLayout{{"frame_[0-9]*.png"}};
const toponav::OutputLayout kVideosLayout{{"*_[0-9]*.mp4"}};  //!< <path_id>_<k>.mp4

/// Whether `file` lies inside `folder` (after resolving symlinks and "..").
bool is_inside(const fs::path& file, const fs::path& folder) {
  const fs::path rel = fs::weakly_canonical(file).lexically_relative(fs::weakly_canonical(folder));
  return !rel.empty() && *rel.begin() != "..";
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void print_timings(const char* what, const RenderTimings& t) {
  std::printf("%s: %d frame(s) in %.2f s (%.1f frames/s; first frame after %.0f ms; encoding %.0f ms/frame)\n", what,
              t.frames, t.total, t.frames / std::max(1e-9, t.total), t.first_frame * 1e3,
              t.frames ? t.encode * 1e3 / t.frames : 0.0);
}

int render_one_trace(const RenderArgs& a, const fs::path& out, Clock::time_point t0) {
  const engine::Trace trace = engine::load_trace(a.trace);
  if (trace.steps.empty()) throw sim::Error(a.trace, "trace has no steps");
  const int n = static_cast<int>(trace.steps.size());
  if (a.step >= n) throw sim::Error(a.trace, "--step " + std::to_string(a.step) + " is past the trace's last step " + std::to_string(n - 1));
  const int first = a.step >= 0 ? a.step : 0, last = a.step >= 0 ? a.step : n - 1;
  toponav::StagingDir staging(out);
  HeadlessRenderer r;
  RenderTimings t = render_trace(r, trace, load_trace_building(trace, a.buildings, furniture_textures()), nullptr, first, last, staging.path(), a.video,
                                 kVideoFps, t0, nullptr, a.tween);
  staging.commit();
  t.total = seconds_since(t0);
  print_timings("render", t);
  std::printf("frames     %s (frame_%04d.png%s)\n", out.c_str(), first, last > first ? " ..." : "");
  if (!a.video.empty())
    std::printf("video      %s (%d frames at %.0f fps)\n", a.video.c_str(), t.video_frames, kVideoFps * a.tween);
  return 0;
}

int render_results(const RenderArgs& a, const fs::path& out, Clock::time_point t0) {
  const fs::path dir = a.results;
  const std::vector<engine::Outcome> outcomes = engine::load_outcomes(dir / "outcomes.json");
  if (!a.filter.empty() && std::find(engine::kFailureTags.begin(), engine::kFailureTags.end(), a.filter) == engine::kFailureTags.end()) {
    std::string known;
    for (const auto& t : engine::kFailureTags) known += (known.empty() ? "" : ", ") + t;
    throw sim::Error("render", "unknown --filter tag '" + a.filter + "' (known: " + known + ")");
  }
  std::vector<const engine::Outcome*> picked;
  for (const auto& o : outcomes)
    if (a.filter.empty() || std::find(o.tags.begin(), o.tags.end(), a.filter) != o.tags.end()) picked.push_back(&o);
  toponav::StagingDir staging(out);
  const fs::path& tmp = staging.path();
  {
    HeadlessRenderer r;
    RenderTimings all;
    PendingVideo pending;  // episode i's video finishes encoding while episode i+1 draws
    for (size_t i = 0; i < picked.size(); ++i) {
      const engine::Outcome& o = *picked[i];
      const engine::Trace trace = engine::load_trace(dir / "traces" / trace_file_name(o.instr_id));
      if (trace.steps.empty()) continue;
      const RenderTimings t = render_trace(r, trace, load_trace_building(trace, a.buildings, furniture_textures()), &o, 0, static_cast<int>(trace.steps.size()) - 1, {},
                                           tmp / (trace_file_name(o.instr_id).substr(0, trace_file_name(o.instr_id).size() - 5) + ".mp4"),
                                           kVideoFps, t0, &pending, a.tween);
      if (i == 0) all.first_frame = t.first_frame;
      all.frames += t.frames;
      all.encode += t.encode;
      std::printf("[%zu/%zu] %s: %d frames\n", i + 1, picked.size(), o.instr_id.c_str(), t.frames);
      std::fflush(stdout);
    }
    pending.wait();
    staging.commit();
    all.total = seconds_since(t0);
    print_timings("render", all);
    std::printf("videos     %s (%zu of %zu episodes%s)\n", out.c_str(), picked.size(), outcomes.size(),
                a.filter.empty() ? "" : (" tagged " + a.filter).c_str());
  }
  return 0;
}

}  // namespace

int cmd_render(const RenderArgs& a) {
  const auto t0 = Clock::now();
  keep_frame_buffers_in_heap();
  if (a.tween < 1 || a.tween > 30) throw sim::Error("render", "--tween " + std::to_string(a.tween) + " is not in 1..30");
  if (a.tween > 1 && a.video.empty() && a.results.empty()) throw sim::Error("render", "--tween needs --video or --results");
  if (a.trace.empty() == a.results.empty()) throw sim::Error("render", "give exactly one of --trace FILE or --results DIR");
  if (!a.filter.empty() && a.results.empty()) throw sim::Error("render", "--filter needs --results");
  if (!a.results.empty() && (a.step >= 0 || !a.video.empty()))
    throw sim::Error("render", "--step and --video go with --trace (--results writes one video per episode)");
  // Outputs are the user's: checked before any frame is drawn.
  const fs::path out = toponav::check_output_folder(a.out, a.trace.empty() ? kVideosLayout : kFramesLayout, a.force);
  if (!a.video.empty()) {
    toponav::check_output_file(a.video);
    if (is_inside(a.video, out))
      throw sim::Error(a.video, "is inside --out " + out.string() + ", which is replaced as a whole; put the video beside it");
  }
  return a.trace.empty() ? render_results(a, out, t0) : render_one_trace(a, out, t0);
}

}  // namespace toponav::app
