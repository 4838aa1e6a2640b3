# The controller library: Eigen and core only (never physics, GL or OpenCV).
add_library(gso_control STATIC
  open_loop.cpp
)
target_link_libraries(gso_control PUBLIC gso_core Eigen3::Eigen)
