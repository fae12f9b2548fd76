# core/: what every module shares and nothing else — the one error type and the one atomic
# writer of files and folders. Depends on the standard library only.
add_library(toponav_core INTERFACE)
add_library(toponav::core ALIAS toponav_core)
target_include_directories(toponav_core INTERFACE ${PROJECT_SOURCE_DIR})
