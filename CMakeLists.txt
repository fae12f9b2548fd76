cmake_minimum_required(VERSION 3.20)
project(toponav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(TOPONAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TOPONAV_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)
option(TOPONAV_BUILD_FUZZERS "Build the libFuzzer harnesses of fuzz/ (clang)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(assimp 5.2 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
if(TOPONAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)  # only app/bench/ links it
endif()

# Where toponav finds resources/ at run time (overridable with TOPONAV_RESOURCES).
set(TOPONAV_RESOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources")

function(toponav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(models)
add_subdirectory(engine)
add_subdirectory(ui)
add_subdirectory(app)
if(TOPONAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(TOPONAV_BUILD_TESTS)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
