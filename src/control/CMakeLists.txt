# The controller library: Eigen and core only (never physics, GL or OpenCV).
add_library(gso_control STATIC
  homeokinetic.cpp
  limits.cpp
  noise.cpp
  open_loop.cpp
  reward.cpp
  rotation.cpp
)
gso_module_headers(gso_control control ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_control PUBLIC gso_core Eigen3::Eigen)
gso_params_header(gso_control_params control ${CMAKE_CURRENT_SOURCE_DIR}/params.h)
