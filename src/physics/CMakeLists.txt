# Simbody robots, servos, contact and the fixed-step integrator. Never includes GL, OpenCV or control.
add_library(gso_physics STATIC
  impulse_solver.cpp
  robot.cpp
  servo.cpp
)
target_link_libraries(gso_physics PUBLIC gso_core Eigen3::Eigen PRIVATE ${Simbody_LIBRARIES})
# Debian's libSimTK* is built without NDEBUG and some Simbody classes inline code that differs with it
# (a Release build with -DNDEBUG crashed in realizeTopology). Translation units that include Simbody
# headers must therefore see the same setting as the library. GCC 12 also reports -Warray-bounds false
# positives from inside SimTK's Vec templates.
target_compile_options(gso_physics PRIVATE -UNDEBUG -Wno-array-bounds)
