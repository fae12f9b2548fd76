// toponav episodes: navigation episodes on a building set; --evaluate-parser scores the
// instruction parser on a real REVERIE file.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "app/commands.h"
#include "core/input_path.h"
#include "core/output_path.h"
#include "engine/episode.h"
#include "engine/episode_generator.h"
#include "engine/instruction.h"
#include "sim/error.h"
#include "sim/region_codes.h"

namespace toponav::app {
namespace fs = std::filesystem;

namespace {

using RoomLabels = std::map<std::string, std::map<std::string, char>>;  // scan → viewpoint → code

// pano_info[scan][viewpoint].region_label of a vp2room_label.json (DESIGN.md); "-" = no label.
RoomLabels load_room_labels(const fs::path& file) {
  toponav::check_input_file(file, "JSON file");
  std::ifstream in(file);
  if (!in) throw sim::Error(file.string(), "cannot be read (" + toponav::open_failure(file) + ")");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw sim::Error(file.string(), "malformed JSON");
  }
  if (!j.is_object() || !j.contains("pano_info") || !j["pano_info"].is_object())
    throw sim::Error(file.string(), "lacks a 'pano_info' object");
  RoomLabels out;
  for (const auto& [scan, vps] : j["pano_info"].items()) {
    if (!vps.is_object()) throw sim::Error(file.string(), "pano_info." + scan + " is not an object");
    for (const auto& [vp, info] : vps.items()) {
      const auto it = info.find("region_label");
      if (it == info.end() || !it->is_string()) continue;
      const std::string code = it->get<std::string>();
      out[scan][vp] = sim::region_code_index(code) ? code[0] : 0;
    }
  }
  return out;
}

std::string code_text(char code) {
  if (!code) return "(none)";
  return std::string(1, code) + " " + std::string(sim::region_code_name(code));
}

void print_parser_report(const engine::ParserReport& r, const std::string& file) {
  std::printf("instruction parser on %s: goal room = type of the region where the path ends\n", file.c_str());
  std::printf("accuracy        %.2f %%  (%d / %d instructions)\n", r.accuracy(), r.correct, r.instructions);
  std::printf("no room named   %d instructions (counted as errors)\n", r.no_room);
  if (r.unlabelled) std::printf("skipped         %d instructions (last viewpoint unlabelled)\n", r.unlabelled);
  std::printf("\nper true room type      correct / total\n");
  std::vector<std::pair<char, std::pair<int, int>>> rows(r.per_code.begin(), r.per_code.end());
  std::stable_sort(rows.begin(), rows.end(), [](const auto& x, const auto& y) { return x.second.second > y.second.second; });
  for (const auto& [code, ct] : rows)
    std::printf("  %-20s %5d / %-5d %6.1f %%\n", code_text(code).c_str(), ct.first, ct.second, 100.0 * ct.first / ct.second);
  std::printf("\nmost frequent errors (true -> parsed)\n");
  std::vector<std::pair<std::pair<char, char>, int>> errors(r.confusion.begin(), r.confusion.end());
  std::stable_sort(errors.begin(), errors.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
  for (size_t i = 0; i < errors.size() && i < 15; ++i)
    std::printf("  %-18s -> %-18s %4d\n", code_text(errors[i].first.first).c_str(),
                code_text(errors[i].first.second).c_str(), errors[i].second);
}

[[maybe_unused]] int evaluate_parser(const std::string& episodes_file, const std::string& labels_file) {
  if (labels_file.empty()) throw sim::Error("episodes", "--evaluate-parser needs --labels vp2room_label.json");
  const std::vector<engine::Episode> episodes = engine::load_episodes(episodes_file);
  const RoomLabels labels = load_room_labels(labels_file);
  const engine::ParserReport r = engine::evaluate_room_parser(episodes, [&](const std::string& scan, const std::string& vp) -> char {
    const auto s = labels.find(scan);
    if (s == labels.end()) return 0;
    const auto v = s->second.find(vp);
    return v == s->second.end() ? 0 : v->second;
  });
  if (r.instructions == 0) throw sim::Error(labels_file, "labels none of the episodes' last viewpoints");
  print_parser_report(r, episodes_file);
  return 0;
}

}  // namespace

int cmd_episodes(const EpisodesArgs& a) {
  if (!a.evaluate_parser.empty()) return evaluate_parser(a.evaluate_parser, a.labels);
  if (a.buildings.empty()) throw sim::Error("episodes", "--buildings DIR is required");
  if (a.out.empty()) throw sim::Error("episodes", "--out FILE is required");
  if (a.task != "area" && a.task != "object") throw sim::Error("episodes", "--task must be area or object, not '" + a.task + "'");
  if (a.count <= 0) throw sim::Error("episodes", "--count must be positive");
  const fs::path out = a.out;
  toponav::check_output_file(out, toponav::OutputKind::kJson);
  const fs::path out_dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (!fs::is_directory(out_dir)) throw sim::Error(out.string(), "folder " + out_dir.string() + " does not exist");

  const engine::Task task = a.task == "area" ? engine::Task::kArea : engine::Task::kObject;
  const bool tty = ::isatty(2);  // progress lines only on a terminal; logs get the summary
  const auto progress = [tty](const std::string& msg) {
    if (tty) std::fprintf(stderr, "\r\033[Kepisodes: %s", msg.c_str());
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<engine::EpisodeSite> sites = engine::load_episode_sites(a.buildings, task, progress);
  const std::vector<engine::Episode> episodes = engine::generate_episodes(sites, task, a.seed, a.count, progress);
  engine::save_episodes(episodes, out);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "%sepisodes: %d %s episodes on %zu buildings in %.1f s -> %s\n", tty ? "\r\033[K" : "",
               a.count, a.task.c_str(), sites.size(), secs, out.string().c_str());
  return 0;
}

}  // namespace toponav::app
