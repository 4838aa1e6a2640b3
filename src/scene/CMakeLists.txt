# Scene files <-> parameter structs, with validation. Never includes Simbody or GL: it sees only the
# plain parameter structs of physics/ and control/.
add_library(gso_scene STATIC
  param_table.cpp
  scene_params.cpp
)
target_link_libraries(gso_scene
  PUBLIC gso_core yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
