# Scene files <-> parameter structs, with validation. Never includes Simbody or GL: it sees only the
# plain parameter headers of physics/, control/ and render/ (their *_params targets).
add_library(gso_scene STATIC
  param_table.cpp
  scene_params.cpp
)
gso_module_headers(gso_scene scene ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_scene
  PUBLIC gso_core gso_control_params gso_physics_params gso_render_params nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt)
