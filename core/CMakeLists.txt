# core/: what every module shares and nothing else — the one error type, the one atomic writer
# of files and folders, and the check of output paths. Depends on the standard library only.
add_library(toponav_core STATIC
  atomic_file.cpp
  input_path.cpp
  interrupt.cpp
  output_path.cpp)
add_library(toponav::core ALIAS toponav_core)
target_include_directories(toponav_core PUBLIC ${PROJECT_SOURCE_DIR})
toponav_warnings(toponav_core)
