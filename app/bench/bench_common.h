#pragma once
/// @file
/// @brief `toponav bench`: what the benchmark files share — the furniture the bench buildings are
/// furnished from, the bench building and episodes — and each file's registration function.
#include <memory>
#include <string>
#include <vector>

#include "engine/episode.h"
#include "sim/building.h"
#include "sim/furniture/library.h"

namespace toponav::app {

/// The furniture every generated bench building is furnished from (loaded once by cmd_bench).
using Furniture = std::shared_ptr<const sim::FurnitureLibrary>;

/// The bench building: TOPONAV_BENCH_BUILDING's folder, else the first generated train building.
/// @throws sim::Error on an unreadable or graph-only folder
std::shared_ptr<const sim::Building> bench_building(const Furniture& furniture);
/// A building of the default test split with at least `rooms` rooms (the 30-room graph).
std::shared_ptr<const sim::Building> building_with_rooms(int rooms, const Furniture& furniture);
/// Area-goal episodes on one building: starts spread over its viewpoints, every goal type.
std::vector<engine::Episode> bench_episodes(const sim::Building& b, int count);

void register_world_benchmarks(std::shared_ptr<const sim::Building> b, Furniture furniture);     //!< bench_world.cpp
void register_agent_benchmarks(Furniture furniture);                                            //!< bench_agent.cpp
void register_debugger_benchmarks(std::shared_ptr<const sim::Building> b);                      //!< bench_debugger.cpp
void register_model_benchmarks(std::shared_ptr<const sim::Building> b, Furniture furniture);     //!< bench_models.cpp

/// `bench --targets` (bench_targets.cpp): the --benchmark_filter of the benchmarks behind the
/// issues' targets, and the run that prints each target beside its measured value.
std::string targets_filter();
int run_targets();

}  // namespace toponav::app
