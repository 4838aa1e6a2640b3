# The loop, recorders and outputs: the one module that sees physics, control and scene together.
add_library(gso_experiment STATIC
  analysis.cpp
  batch.cpp
  csv.cpp
  figures.cpp
  golden_scenes.cpp
  json_file.cpp
  loop.cpp
  progress.cpp
  provenance.cpp
  record.cpp
  replay.cpp
  report.cpp
  reproduce.cpp
  run.cpp
  run_dirs.cpp
  scenes.cpp
  slurm.cpp
  sphere_study.cpp
  stats.cpp
  sweep.cpp
  video.cpp
  workers.cpp
)
gso_module_headers(gso_experiment experiment ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_experiment
  PUBLIC gso_scene nlohmann_json::nlohmann_json  # report.h takes a summary as JSON
  PRIVATE gso_physics gso_control gso_render fmt::fmt)

# The figures' shared gnuplot style (figure_style.gp) is built in, so gso draws the same figures from any working
# directory; editing the file reconfigures and rebuilds.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/figure_style.gp)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/figure_style.gp gso_figure_style)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
gso_raw_string(gso_figure_style_literal "${gso_figure_style}" gso_gp figure_style.gp)
gso_write_if_changed(${CMAKE_CURRENT_BINARY_DIR}/generated/experiment/figure_style.h
  "// Generated from src/experiment/figure_style.gp; do not edit.\n#pragma once\n\nnamespace gso::experiment {\n\
inline constexpr const char* kFigureStyle = ${gso_figure_style_literal};\n}  // namespace gso::experiment\n")
target_include_directories(gso_experiment PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
