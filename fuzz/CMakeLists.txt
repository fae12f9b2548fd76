# fuzz/: libFuzzer harnesses (clang only), one executable per parser: fuzz_<name>. Built in the
# sanitizer build folder (clang, ASan + UBSan, -fsanitize=fuzzer-no-link everywhere) by
# scripts/test-sanitizers.sh and scripts/fuzz.sh, which also run them (fuzz/README.md).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TOPONAV_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++-14")
endif()
find_package(ZLIB REQUIRED)
set(TOPONAV_FUZZ_PARSERS connectivity vp2room building episodes results results_csv trace weights regions type_markov instruction)
add_custom_target(toponav_fuzzers)
foreach(name IN LISTS TOPONAV_FUZZ_PARSERS)
  string(TOUPPER ${name} upper)
  add_executable(fuzz_${name} fuzz_parsers.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE TOPONAV_FUZZ_${upper} TOPONAV_FUZZ_SEEDS="${CMAKE_CURRENT_SOURCE_DIR}/seeds")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE toponav::engine toponav::sim toponav::models ZLIB::ZLIB)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(toponav_fuzzers fuzz_${name})
endforeach()
