# The controller library: Eigen and core only (never physics, GL or OpenCV).
add_library(gso_control STATIC
  homeokinetic.cpp
  noise.cpp
  open_loop.cpp
  reward.cpp
  rotation.cpp
)
target_link_libraries(gso_control PUBLIC gso_core Eigen3::Eigen)
