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
#include "app/debugger/live_session.h"
#include "ui/image_output.h"
#include "app/debugger/results_session.h"
#include "app/debugger/trace_frames.h"
#include "core/atomic_file.h"
#include "core/interrupt.h"
#include "core/output_path.h"
#include "engine/eval_run.h"
#include "engine/results_io.h"
#include "sim/error.h"

namespace toponav::app {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kVideoFps = 2.0;  //!< one frame per step, two steps per second of video

/// What each form writes into its --out: frames of one trace, or one video per episode.
/// Narrow on purpose: a folder of the user's own videos (any "*.mp4") is not toponav's to replace.
const toponav::OutputLayout kFramesLayout{kFrameFile};
const toponav::OutputLayout kVideosLayout{toponav::OutputEntry::file("*_+([0-9]).mp4", toponav::OutputKind::kMp4)};  //!< <path_id>_<k>.mp4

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

/// "K:VIEWPOINT" / "K:STOP" against the trace: step K and the forced candidate's id ("" = STOP).
std::pair<int, std::string> parse_override(const std::string& spec, const engine::Trace& t, const std::string& file) {
  const size_t colon = spec.find(':');
  int k = -1;
  try {
    size_t used = 0;
    k = colon == std::string::npos ? -1 : std::stoi(spec.substr(0, colon), &used);
    if (used != colon) k = -1;
  } catch (const std::exception&) {
    k = -1;
  }
  if (k < 0) throw sim::Error("render", "--override '" + spec + "': expected K:VIEWPOINT or K:STOP (K a step, 0-based)");
  if (k >= static_cast<int>(t.steps.size()))
    throw sim::Error(file, "--override step " + std::to_string(k) + " is past the trace's last step " +
                               std::to_string(static_cast<int>(t.steps.size()) - 1));
  const std::string what = spec.substr(colon + 1);
  if (what == "STOP") return {k, ""};
  std::vector<std::string> matches;
  std::string all;
  for (const auto& c : t.steps[static_cast<size_t>(k)].candidates) {
    if (!what.empty() && c.viewpoint.rfind(what, 0) == 0) matches.push_back(c.viewpoint);
    all += (all.empty() ? "" : ", ") + c.viewpoint.substr(0, 8);
  }
  if (matches.size() != 1)
    throw sim::Error(file, "--override '" + spec + "': " + (matches.empty() ? "no" : "more than one") + " candidate of step " +
                               std::to_string(k) + " starts with '" + what + "' (candidates: " + all + "; or STOP)");
  return {k, matches.front()};
}

int render_override(const RenderArgs& a, const fs::path& out, Clock::time_point t0) {
  const engine::Trace trace = engine::load_trace(a.trace);
  if (trace.steps.empty()) throw sim::Error(a.trace, "trace has no steps");
  const auto [k, forced] = parse_override(a.override_at, trace, a.trace);
  const auto building = load_trace_building(trace, a.buildings, furniture_textures());
  LiveSession session = LiveSession::from_trace(agent_for_trace(trace, building), trace);
  const int b = session.override_step(0, k, forced);
  const engine::Trace& branch = session.branch(b).trace;
  toponav::StagingDir staging(out);
  HeadlessRenderer r;
  RenderTimings t = render_side_by_side(r, {&trace, building, nullptr, "recorded"},
                                        {&branch, building, nullptr, session.branch(b).name}, staging.path(), a.video,
                                        kVideoFps, t0);
  staging.commit();
  t.total = seconds_since(t0);
  print_timings("render", t);
  // the branch's name counts steps from 1 as the frames do; --override K counts from 0
  std::printf("branch     %s (--override %d): %zu step%s, %s (recorded: %zu step%s, %s)\n", session.branch(b).name.c_str(), k,
              branch.steps.size(), branch.steps.size() == 1 ? "" : "s", branch.stopped ? "stopped" : "out of steps",
              trace.steps.size(), trace.steps.size() == 1 ? "" : "s", trace.stopped ? "stopped" : "out of steps");
  std::printf("frames     %s (frame_0000.png ..., recorded left, branch right)\n", out.c_str());
  if (!a.video.empty()) std::printf("video      %s (%d frames at %.0f fps)\n", a.video.c_str(), t.video_frames, kVideoFps);
  return 0;
}

/// One episode of one or two results directories: its frames, or both runs side by side.
int render_episode(const RenderArgs& a, const fs::path& out, Clock::time_point t0) {
  struct Side {
    engine::Trace trace;
    engine::Outcome outcome;
    std::shared_ptr<const sim::Building> building;
    std::string label;
  };
  std::vector<Side> sides;
  if (a.results.size() == 2) engine::check_comparable_runs(a.results[0], a.results[1]);
  for (size_t i = 0; i < a.results.size(); ++i) {
    const fs::path dir = a.results[i];
    const std::vector<engine::Outcome> outcomes = engine::load_outcomes(dir / "outcomes.json");
    auto it = std::find_if(outcomes.begin(), outcomes.end(), [&](const engine::Outcome& o) { return o.instr_id == a.episode; });
    if (it == outcomes.end()) throw sim::Error((dir / "outcomes.json").string(), "no episode '" + a.episode + "'");
    Side s;
    s.trace = engine::load_entry_trace(dir / "traces" / trace_file_name(a.episode), a.episode);
    if (s.trace.steps.empty()) throw sim::Error(dir.string(), "the trace of " + a.episode + " has no steps");
    s.outcome = *it;
    s.building = load_trace_building(s.trace, a.buildings, furniture_textures());
    s.label = std::string(i == 0 ? "A: " : "B: ") + s.trace.agent + " (" + toponav::without_trailing_slash(fs::absolute(dir).lexically_normal()).filename().string() + ")";
    sides.push_back(std::move(s));
  }
  toponav::StagingDir staging(out);
  HeadlessRenderer r;
  RenderTimings t;
  if (sides.size() == 1) {
    t = render_trace(r, sides[0].trace, sides[0].building, &sides[0].outcome, 0, static_cast<int>(sides[0].trace.steps.size()) - 1,
                     staging.path(), a.video, kVideoFps, t0, nullptr, a.tween);
  } else {
    t = render_side_by_side(r, {&sides[0].trace, sides[0].building, &sides[0].outcome, sides[0].label},
                            {&sides[1].trace, sides[1].building, &sides[1].outcome, sides[1].label}, staging.path(), a.video,
                            kVideoFps, t0);
  }
  staging.commit();
  t.total = seconds_since(t0);
  print_timings("render", t);
  std::printf("frames     %s (frame_0000.png ...%s)\n", out.c_str(), sides.size() == 2 ? ", run A left, run B right" : "");
  if (!a.video.empty()) std::printf("video      %s (%d frames)\n", a.video.c_str(), t.video_frames);
  return 0;
}

int render_results(const RenderArgs& a, const fs::path& out, Clock::time_point t0) {
  const fs::path dir = a.results.front();
  const std::vector<engine::Outcome> outcomes = engine::load_outcomes(dir / "outcomes.json");
  if (!a.filter.empty() && std::find(engine::kFailureTags.begin(), engine::kFailureTags.end(), a.filter) == engine::kFailureTags.end()) {
    std::string known;
    for (const auto& t : engine::kFailureTags) known += (known.empty() ? "" : ", ") + t;
    throw sim::Error("render", "unknown --filter tag '" + a.filter + "' (known: " + known + ")");
  }
  std::vector<const engine::Outcome*> picked;
  for (const auto& o : outcomes)
    if (a.filter.empty() || std::find(o.tags.begin(), o.tags.end(), a.filter) != o.tags.end()) picked.push_back(&o);
  const size_t matching = picked.size();
  std::string shard_note;
  if (!a.shard.empty()) {  // this machine's block of the episodes picked, in results order
    const auto [i, n] = engine::parse_shard(a.shard);
    const auto [first, end] = engine::shard_range(static_cast<int>(picked.size()), i, n);
    picked = std::vector<const engine::Outcome*>(picked.begin() + first, picked.begin() + end);
    shard_note = ", shard " + a.shard + ": " + std::to_string(picked.size()) + " of " + std::to_string(matching);
  }
  toponav::StagingDir staging(out);
  const fs::path& tmp = staging.path();
  {
    HeadlessRenderer r;
    RenderTimings all;
    PendingVideo pending;  // episode i's video finishes encoding while episode i+1 draws
    for (size_t i = 0; i < picked.size(); ++i) {
      const engine::Outcome& o = *picked[i];
      const engine::Trace trace = engine::load_entry_trace(dir / "traces" / trace_file_name(o.instr_id), o.instr_id);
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
    std::printf("videos     %s (%zu of %zu episodes%s%s)\n", out.c_str(), picked.size(), outcomes.size(),
                a.filter.empty() ? "" : (" tagged " + a.filter).c_str(), shard_note.c_str());
  }
  return 0;
}

}  // namespace

int cmd_render(const RenderArgs& a) {
  toponav::stop_gracefully_on_signal();  // Ctrl-C: stop between frames, write nothing
  const auto t0 = Clock::now();
  keep_frame_buffers_in_heap();
  if (a.tween < 1 || a.tween > 30) throw sim::Error("render", "--tween " + std::to_string(a.tween) + " is not in 1..30");
  if (a.tween > 1 && a.video.empty() && a.results.empty()) throw sim::Error("render", "--tween needs --video or --results");
  if (a.trace.empty() == a.results.empty()) throw sim::Error("render", "give exactly one of --trace FILE or --results DIR");
  if (a.results.size() > 2) throw sim::Error("render", "--results at most twice (run A, run B)");
  if (a.results.size() == 2 && a.episode.empty()) throw sim::Error("render", "two --results need --episode ID (the episode to show side by side)");
  if (!a.episode.empty() && a.results.empty()) throw sim::Error("render", "--episode goes with --results");
  if (!a.episode.empty() && !a.filter.empty()) throw sim::Error("render", "--episode and --filter exclude each other");
  if (!a.shard.empty() && (a.results.empty() || !a.episode.empty()))
    throw sim::Error("render", "--shard goes with --results (a whole run's videos), not --trace or --episode");
  if (!a.shard.empty()) engine::parse_shard(a.shard);  // a bad I/N fails before any work
  if (!a.override_at.empty() && a.trace.empty()) throw sim::Error("render", "--override goes with --trace");
  if (!a.override_at.empty() && (a.step >= 0 || a.tween > 1)) throw sim::Error("render", "--override renders every step, one frame each (no --step, --tween)");
  if (a.results.size() == 2 && a.tween > 1) throw sim::Error("render", "--tween is for one run (not side by side)");
  if (!a.filter.empty() && a.results.empty()) throw sim::Error("render", "--filter needs --results");
  const bool frames = !a.trace.empty() || !a.episode.empty();  // a folder of frames, else of videos
  if (!a.results.empty() && a.episode.empty() && (a.step >= 0 || !a.video.empty()))
    throw sim::Error("render", "--step and --video go with --trace or --episode (--results alone writes one video per episode)");
  if (!a.episode.empty() && a.step >= 0) throw sim::Error("render", "--step goes with --trace");
  // Outputs are the user's: checked before any frame is drawn.
  const fs::path out = toponav::check_output_folder(a.out, frames ? kFramesLayout : kVideosLayout, a.force);
  if (!a.video.empty()) {
    toponav::check_output_file(a.video, toponav::OutputKind::kMp4);
    if (is_inside(a.video, out))
      throw sim::Error(a.video, "is inside --out " + out.string() + ", which is replaced as a whole; put the video beside it");
  }
  if (!a.override_at.empty()) return render_override(a, out, t0);
  if (!a.episode.empty()) return render_episode(a, out, t0);
  return a.trace.empty() ? render_results(a, out, t0) : render_one_trace(a, out, t0);
}

}  // namespace toponav::app
