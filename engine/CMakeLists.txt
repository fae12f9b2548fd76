# engine/ (agent, episodes, evaluation) arrives with the oracle-loop issue.
add_library(toponav_engine INTERFACE)
add_library(toponav::engine ALIAS toponav_engine)
target_link_libraries(toponav_engine INTERFACE toponav::sim toponav::models)
