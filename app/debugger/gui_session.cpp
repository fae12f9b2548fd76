#include "app/debugger/gui_session.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/debugger/step_images.h"
#include "sim/building_io.h"
#include "sim/error.h"
#include "ui/episode_browser_panel.h"

namespace toponav::app {
namespace fs = std::filesystem;

GuiSession GuiSession::replay(engine::Trace trace, const std::string& buildings_override,
                              std::shared_ptr<sim::TextureStore> textures) {
  GuiSession s;
  if (trace.steps.empty()) throw sim::Error(trace.instr_id, "trace has no steps");
  s.building_ = load_trace_building(trace, buildings_override, std::move(textures));
  s.replay_ = std::move(trace);
  return s;
}

GuiSession GuiSession::results(const std::vector<std::string>& dirs, const std::string& buildings_override,
                               std::shared_ptr<sim::TextureStore> textures) {
  GuiSession s;
  s.results_ = std::make_unique<ResultsSession>(dirs.at(0), buildings_override, dirs.size() > 1 ? dirs[1] : "",
                                              std::move(textures));
  if (s.results_->list().outcomes.empty()) throw sim::Error(dirs[0], "no episodes");
  s.results_->open(ui::filter_episodes(s.results_->list(), "").front());  // with two runs: the first flip
  return s;
}

GuiSession GuiSession::live(const std::string& buildings, const std::string& episodes_file,
                            std::shared_ptr<sim::TextureStore> textures) {
  GuiSession s;
  const auto episodes = engine::load_episodes(episodes_file);
  if (episodes.empty()) throw sim::Error(episodes_file, "no episodes");
  s.live_episode_ = episodes.front();
  s.building_ = std::make_shared<const sim::Building>(sim::load_building(fs::path(buildings) / s.live_episode_.scan, true, std::move(textures)));
  engine::Agent agent = live_agent(s.building_, s.live_episode_, "G,P,M", 15, 3);
  engine::Trace header = engine::trace_header(fs::path(buildings), s.live_episode_, 0, agent.config(),
                                              agent.modules().slot_names(agent.config().spec));
  s.live_ = std::make_unique<LiveSession>(std::move(agent), header);
  s.live_->step(0);
  return s;
}

ShownTraces GuiSession::shown() {
  ShownTraces out;
  if (live_) {
    const Branch& br = live_->branch(current_branch_);
    out.traces[0] = &br.trace;
    out.labels[0] = br.name;
    shown_branch_[0] = current_branch_;
    if (br.parent >= 0 || current_branch_ > 0) {
      const int other = br.parent >= 0 ? br.parent : 0;
      // the branch being stepped on the left (it owns the timeline), its origin on the right
      out.traces[1] = &live_->branch(other).trace;
      out.labels[1] = live_->branch(other).name;
      shown_branch_[1] = other;
      out.count = 2;
    }
    for (int i = 0; i < out.count; ++i)
      if (shown_branch_[i] == 0) out.outcomes[i] = replay_outcome_;  // the unchanged recording
    out.key = "l" + std::to_string(live_generation_) + "/" + std::to_string(current_branch_);
    out.building = building_;
  } else if (results_) {
    out.traces[0] = &results_->trace();
    out.outcomes[0] = results_->outcome();
    if (results_->trace_b()) {  // two runs side by side, synchronised by step
      out.traces[1] = results_->trace_b();
      out.outcomes[1] = results_->outcome_b();
      out.labels[0] = results_->label_a();
      out.labels[1] = results_->label_b();
      out.count = 2;
    }
    out.key = "r" + std::to_string(results_->current());
    out.building = results_->building();
  } else {
    out.traces[0] = &replay_;
    out.key = "t";
    out.building = building_;
  }
  return out;
}

void GuiSession::carry_out(ui::UiState& ui) {
  try {
    if (results_ && ui.picked_episode && *ui.picked_episode != results_->current()) {
      results_->open(*ui.picked_episode);
      live_.reset();  // branches belong to the episode they forked from
      ui.live = false;
      ui.step = 0;
    }
    if (!live_ && ui.clicked_candidate) {
      // Replay branching: reconstruct the recorded agent (re-run through the trace's actions),
      // then override like live mode; the recording stays beside the branch.
      const bool b_side = results_ && ui.clicked_view == 1 && results_->trace_b();
      const engine::Trace& t = b_side ? *results_->trace_b() : results_ ? results_->trace() : replay_;
      if (results_) building_ = results_->building();
      live_ = std::make_unique<LiveSession>(LiveSession::from_trace(agent_for_trace(t, building_), t));
      replay_outcome_ = b_side ? results_->outcome_b() : results_ ? results_->outcome() : nullptr;
      live_episode_ = t.episode;
      current_branch_ = 0;
      ui.clicked_view = 0;
      ++live_generation_;
      ui.live = true;
    }
    if (live_) {
      const int at = shown_branch_[std::clamp(ui.clicked_view, 0, 1)];
      const Branch& br = live_->branch(ui.clicked_candidate ? at : current_branch_);
      const int k = std::clamp(ui.step, 0, static_cast<int>(br.trace.steps.size()) - 1);
      if (ui.clicked_candidate && k < static_cast<int>(br.trace.steps.size())) {
        const auto& rec = br.trace.steps[static_cast<size_t>(k)];
        const std::string forced =
            *ui.clicked_candidate < 0 ? "" : rec.candidates[static_cast<size_t>(*ui.clicked_candidate)].viewpoint;
        current_branch_ = live_->override_step(ui.clicked_candidate ? at : current_branch_, k, forced, 0);
      } else if (ui.step_live && live_->step(current_branch_)) {
        ui.step = static_cast<int>(live_->branch(current_branch_).trace.steps.size()) - 1;
      } else if (ui.rerun) {
        auto agent = live_agent(building_, live_episode_, ui.spec(), ui.max_steps, ui.top_k);
        current_branch_ = live_->add_branch(std::move(agent), ui.spec());
        live_->run(current_branch_);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "toponav: gui: %s\n", e.what());
  }
  ui.clear_intents();
}

}  // namespace toponav::app
