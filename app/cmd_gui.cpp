// toponav gui: the debugger in a GLFW window. Replay (--trace), a results browser (--results)
// or live mode (--buildings + --episodes: an agent stepped by hand, overrides as branches, shown
// side by side with the branch they forked from). The panels are the ones `render` draws.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cfloat>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "app/commands.h"
#include "app/gl_renderer.h"
#include "app/image_output.h"
#include "app/live_session.h"
#include "app/learned_models.h"
#include "app/resources.h"
#include "app/results_session.h"
#include "app/step_images.h"
#include "engine/episode.h"
#include "imgui_impl_glfw.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "ui/debugger_frame.h"
#include "ui/episode_browser_panel.h"
#include "ui/timeline_panel.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

constexpr int kWidth = 1280, kHeight = 720;

struct GlfwWindowDeleter {
  void operator()(GLFWwindow* w) const {
    glfwDestroyWindow(w);
    glfwTerminate();
  }
};
struct ImGuiContextDeleter {
  void operator()(ImGuiContext* c) const { ImGui::DestroyContext(c); }
};

/// What the window shows: up to two traces, each with its images.
struct Shown {
  const engine::Trace* trace = nullptr;
  std::unique_ptr<StepImages> images;
  std::string label;
};

engine::Agent make_agent(std::shared_ptr<const sim::Building> b, const engine::Episode& e, const std::string& spec,
                         int max_steps, int top_k) {
  engine::AgentConfig cfg;
  cfg.spec = engine::AgentSpec::parse(spec);
  cfg.max_steps = max_steps;
  cfg.top_k = top_k;
  std::shared_ptr<const engine::TypeMarkovTable> markov;
  if (cfg.spec.subgoal && !cfg.spec.subgoal_oracle)
    markov = std::make_shared<const engine::TypeMarkovTable>(engine::load_type_markov(resources_dir() / "type_markov.json"));
  sim::SimulatorConfig sc;
  sc.render = false;  // the window renders panoramas itself (StepImages), at the trace's size
  return engine::Agent(sim::Simulator(std::move(b), sc), e, 0, cfg, engine::AgentModules::resolve(cfg.spec, markov, learned_perception_for(cfg.spec)));
}

}  // namespace

int cmd_gui(const GuiArgs& a) {
  const int modes = !a.trace.empty() + !a.results.empty() + (!a.buildings.empty() || !a.episodes.empty());
  if (modes != 1) throw sim::Error("gui", "give one of --trace FILE, --results DIR, or --buildings DIR --episodes FILE");
  if (a.results.size() > 2) throw sim::Error("gui", "--results takes one directory, or two to compare (A and B)");
  if (a.trace.empty() && a.results.empty() && (a.buildings.empty() || a.episodes.empty()))
    throw sim::Error("gui", "live mode needs both --buildings DIR and --episodes FILE");
  const char* display = std::getenv("DISPLAY");
  if ((!display || !*display) && !std::getenv("WAYLAND_DISPLAY")) {
    std::fprintf(stderr, "toponav gui: no display (DISPLAY is not set); use `toponav render --trace FILE --out DIR` for headless frames\n");
    return 1;
  }
  // Data first: a bad input fails before a window opens.
  std::unique_ptr<ResultsSession> results;
  std::unique_ptr<LiveSession> live;
  std::shared_ptr<const sim::Building> building;
  engine::Trace replay;
  engine::Episode live_episode;
  if (!a.results.empty()) {
    results = std::make_unique<ResultsSession>(a.results[0], a.buildings, a.results.size() > 1 ? a.results[1] : "");
    if (results->list().outcomes.empty()) throw sim::Error(a.results[0], "no episodes");
    results->open(ui::filter_episodes(results->list(), "").front());  // with two runs: the first flip
  } else if (!a.trace.empty()) {
    replay = engine::load_trace(a.trace);
    if (replay.steps.empty()) throw sim::Error(a.trace, "trace has no steps");
    building = load_trace_building(replay, a.buildings);
  } else {
    const auto episodes = engine::load_episodes(a.episodes);
    if (episodes.empty()) throw sim::Error(a.episodes, "no episodes");
    live_episode = episodes.front();
    building = std::make_shared<const sim::Building>(sim::load_building(fs::path(a.buildings) / live_episode.scan));
    engine::Trace header;
    header.buildings_root = fs::absolute(a.buildings).lexically_normal().string();
    header.building = live_episode.scan;
    header.instr_id = live_episode.instr_id(0);
    header.instruction = live_episode.instructions.empty() ? "" : live_episode.instructions.front();
    header.episode = live_episode;
    live = std::make_unique<LiveSession>(make_agent(building, live_episode, "G,P,M", 15, 3), header);
    live->step(0);
  }

  if (!glfwInit()) {
    std::fprintf(stderr, "toponav gui: cannot open the display %s; use `toponav render` for headless frames\n", display ? display : "");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  std::unique_ptr<GLFWwindow, GlfwWindowDeleter> window(glfwCreateWindow(kWidth, kHeight, "toponav", nullptr, nullptr));
  if (!window) {
    glfwTerminate();
    std::fprintf(stderr, "toponav gui: cannot create a GL 3.3 window; use `toponav render` for headless frames\n");
    return 1;
  }
  glfwMakeContextCurrent(window.get());
  glfwSwapInterval(a.screenshot.empty() ? 1 : 0);
  std::unique_ptr<ImGuiContext, ImGuiContextDeleter> imgui(ImGui::CreateContext());
  ImGui::GetIO().IniFilename = nullptr;  // fixed layout: nothing worth saving
  ui::apply_style();
  ImGui_ImplGlfw_InitForOpenGL(window.get(), true);
  int rc = 0;
  {
    GlRenderer gl([](const char* n) -> void* { return reinterpret_cast<void*>(glfwGetProcAddress(n)); });
    ui::UiState ui;
    ui.live = live != nullptr;
    int current_branch = 0;
    int shown_branch[2] = {0, 0};       // live branch index of each view
    int live_generation = 0;            // bumped when a replay turns into a live session
    const engine::Outcome* replay_outcome = nullptr;
    Shown shown[2];
    int shown_count = 1;
    std::string shown_key;  // which traces the Shown slots hold
    auto building_of_results = [&] { return results->building(); };
    for (int frame = 1; !glfwWindowShouldClose(window.get()); ++frame) {
      glfwPollEvents();
      // (re)bind what is shown: a results episode, the replay, or live branches side by side
      std::string key;
      const engine::Trace* traces[2] = {nullptr, nullptr};
      std::string labels[2];
      int count = 1;
      const engine::Outcome* outcomes[2] = {nullptr, nullptr};
      if (live) {
        const Branch& br = live->branch(current_branch);
        traces[0] = &br.trace;
        labels[0] = br.name;
        shown_branch[0] = current_branch;
        if (br.parent >= 0 || current_branch > 0) {
          const int other = br.parent >= 0 ? br.parent : 0;
          // the branch being stepped on the left (it owns the timeline), its origin on the right
          traces[1] = &live->branch(other).trace;
          labels[1] = live->branch(other).name;
          shown_branch[1] = other;
          count = 2;
        }
        for (int i = 0; i < count; ++i)
          if (shown_branch[i] == 0) outcomes[i] = replay_outcome;  // the unchanged recording
        key = "l" + std::to_string(live_generation) + "/" + std::to_string(current_branch);
      } else if (results) {
        traces[0] = &results->trace();
        outcomes[0] = results->outcome();
        if (results->trace_b()) {  // two runs side by side, synchronised by step
          traces[1] = results->trace_b();
          outcomes[1] = results->outcome_b();
          labels[0] = results->label_a();
          labels[1] = results->label_b();
          count = 2;
        }
        key = "r" + std::to_string(results->current());
      } else {
        traces[0] = &replay;
        key = "t";
      }
      if (key != shown_key) {
        for (int i = 0; i < 2; ++i) shown[i] = Shown{};
        for (int i = 0; i < count; ++i) {
          const auto b = results && !live ? building_of_results() : building;
          shown[i].trace = traces[i];
          shown[i].images = std::make_unique<StepImages>(gl, b, traces[i]->pano_width, traces[i]->pano_height);
        }
        shown_key = key;
      }
      shown_count = count;
      ImGui_ImplGlfw_NewFrame();
      if (!a.screenshot.empty()) ImGui::GetIO().MousePos = {-FLT_MAX, -FLT_MAX};  // no hover in screenshots
      gl.new_frame();
      ImGui::NewFrame();
      int longest = 0;
      for (int i = 0; i < shown_count; ++i) longest = std::max(longest, static_cast<int>(shown[i].trace->steps.size()));
      ui::advance_playback(ui, longest, ImGui::GetIO().DeltaTime);
      ui::EpisodeView views[2];
      ui::FrameInput in;
      in.view_count = shown_count;
      in.list = results ? &results->list() : nullptr;
      in.sidebar = live != nullptr || results != nullptr;
      for (int i = 0; i < shown_count; ++i) {
        views[i].trace = shown[i].trace;
        views[i].step = std::clamp(ui.step, 0, static_cast<int>(shown[i].trace->steps.size()) - 1);
        views[i].outcome = outcomes[i];
        views[i].label = labels[i];
        shown[i].images->fill(views[i], ui.overlay);
        in.views[i] = &views[i];
      }
      int w = kWidth, h = kHeight;
      glfwGetFramebufferSize(window.get(), &w, &h);
      ui::draw_frame(in, ui, static_cast<float>(w), static_cast<float>(h));
      gl.render(w, h);
      if (!a.screenshot.empty() && frame >= a.frames) {
        write_png_atomically(gl.read_pixels(w, h), a.screenshot);
        break;
      }
      glfwSwapBuffers(window.get());
      // carry out the intents of this frame
      try {
        if (results && ui.picked_episode && *ui.picked_episode != results->current()) {
          results->open(*ui.picked_episode);
          live.reset();  // branches belong to the episode they forked from
          ui.live = false;
          ui.step = 0;
        }
        if (!live && ui.clicked_candidate) {
          // Replay branching: reconstruct the recorded agent (re-run through the trace's actions),
          // then override like live mode; the recording stays beside the branch.
          const bool b_side = results && ui.clicked_view == 1 && results->trace_b();
          const engine::Trace& t = b_side ? *results->trace_b() : results ? results->trace() : replay;
          if (results) building = results->building();
          live = std::make_unique<LiveSession>(LiveSession::from_trace(agent_for_trace(t, building), t));
          replay_outcome = b_side ? results->outcome_b() : results ? results->outcome() : nullptr;
          live_episode = t.episode;
          current_branch = 0;
          ui.clicked_view = 0;
          ++live_generation;
          ui.live = true;
        }
        if (live) {
          const int at = shown_branch[std::clamp(ui.clicked_view, 0, 1)];
          const Branch& br = live->branch(ui.clicked_candidate ? at : current_branch);
          const int k = std::clamp(ui.step, 0, static_cast<int>(br.trace.steps.size()) - 1);
          if (ui.clicked_candidate && k < static_cast<int>(br.trace.steps.size())) {
            const auto& rec = br.trace.steps[static_cast<size_t>(k)];
            const std::string forced = *ui.clicked_candidate < 0 ? "" : rec.candidates[static_cast<size_t>(*ui.clicked_candidate)].viewpoint;
            current_branch = live->override_step(ui.clicked_candidate ? at : current_branch, k, forced, 0);
          } else if (ui.step_live && live->step(current_branch)) {
            ui.step = static_cast<int>(live->branch(current_branch).trace.steps.size()) - 1;
          } else if (ui.rerun) {
            auto agent = make_agent(building, live_episode, ui.spec(), ui.max_steps, ui.top_k);
            current_branch = live->add_branch(std::move(agent), ui.spec());
            live->run(current_branch);
          }
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "toponav gui: %s\n", e.what());
      }
      ui.clear_intents();
    }
    for (auto& s : shown) s.images.reset();
  }
  ImGui_ImplGlfw_Shutdown();
  return rc;
}

}  // namespace toponav::app
