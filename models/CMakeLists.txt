# models/: tensors, reverse-mode autodiff, layers, losses, Adam and weight files, on Eigen.
find_package(ZLIB REQUIRED)
add_library(toponav_models STATIC
  tensor.cpp
  autograd.cpp
  ops.cpp
  allocator.cpp
  parallel.cpp
  init.cpp
  conv.cpp
  batch_norm.cpp
  layers.cpp
  losses.cpp
  optim.cpp
  weights_io.cpp
  room_classifier.cpp
  same_room.cpp
  room_classifier_training.cpp
  cggn.cpp
  view_net.cpp
  navigator_net.cpp
)
add_library(toponav::models ALIAS toponav_models)
target_include_directories(toponav_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(toponav_models PUBLIC toponav::core Eigen3::Eigen PRIVATE ZLIB::ZLIB Threads::Threads)
toponav_warnings(toponav_models)
