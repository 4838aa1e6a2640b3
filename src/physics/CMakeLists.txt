# Simbody robots, servos, contact and the fixed-step integrator. Never includes GL, OpenCV or control.
add_library(gso_physics STATIC
  impulse_solver.cpp
  robot.cpp
  robot_definition.cpp
  robots/barrel.cpp
  robots/robots.cpp
  robots/sphere.cpp
  servo.cpp
)
gso_module_headers(gso_physics physics ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_physics PUBLIC gso_core Eigen3::Eigen PRIVATE ${Simbody_LIBRARIES})
gso_params_header(gso_physics_params physics ${CMAKE_CURRENT_SOURCE_DIR}/params.h)
# Simbody's classes inline code that differs with NDEBUG (StateImpl has extra members with asserts on; a
# mismatch crashed in realizeTopology), so translation units that include Simbody headers see the library's
# setting: Debian's libSimTK* is built without NDEBUG, scripts/build-simbody's with it. GCC 12 also reports
# -Warray-bounds false positives from inside SimTK's Vec templates.
target_compile_options(gso_physics PRIVATE -Wno-array-bounds)
if(GSO_SIMBODY_NDEBUG)
  target_compile_definitions(gso_physics PRIVATE NDEBUG)
else()
  target_compile_options(gso_physics PRIVATE -UNDEBUG)
endif()
