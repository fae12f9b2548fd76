# models/ (tensors, layers, weight files) arrives with the learned-perception issue.
add_library(toponav_models INTERFACE)
add_library(toponav::models ALIAS toponav_models)
target_link_libraries(toponav_models INTERFACE Eigen3::Eigen)
