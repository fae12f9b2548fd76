# app/bench/: `toponav bench` — the only target that links Google Benchmark (PRIVATE).
add_library(toponav_bench STATIC cmd_bench.cpp bench_world.cpp bench_agent.cpp bench_debugger.cpp bench_models.cpp bench_targets.cpp)
target_include_directories(toponav_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_bench PUBLIC toponav::debugger PRIVATE benchmark::benchmark nlohmann_json::nlohmann_json Threads::Threads)
toponav_warnings(toponav_bench)
