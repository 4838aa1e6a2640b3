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
  record.cpp
  replay.cpp
  report.cpp
  reproduce.cpp
  run.cpp
  run_dirs.cpp
  scenes.cpp
  slurm.cpp
  stats.cpp
  sweep.cpp
  video.cpp
)
gso_module_headers(gso_experiment experiment ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_experiment
  PUBLIC gso_scene nlohmann_json::nlohmann_json  # report.h takes a summary as JSON
  PRIVATE gso_physics gso_control gso_render fmt::fmt)

# The figures' shared gnuplot style (figure_style.gp) is built in, so gso draws the same figures from any working
# directory; editing the file reconfigures and rebuilds.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/figure_style.gp)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/figure_style.gp gso_figure_style)
string(FIND "${gso_figure_style}" ")gso_gp\"" gso_bad_delimiter)
if(NOT gso_bad_delimiter EQUAL -1)
  message(FATAL_ERROR "figure_style.gp contains the raw-string delimiter")
endif()
set(gso_figure_style_header ${CMAKE_CURRENT_BINARY_DIR}/generated/experiment/figure_style.h)
set(gso_figure_style_text "// Generated from src/experiment/figure_style.gp; do not edit.\n#pragma once\n\n")
string(APPEND gso_figure_style_text "namespace gso::experiment {\ninline constexpr const char* kFigureStyle = ")
string(APPEND gso_figure_style_text "R\"gso_gp(${gso_figure_style})gso_gp\";\n}  // namespace gso::experiment\n")
# Written only when the text changed (file(CONFIGURE) would also replace any @NAME@ in the style).
if(EXISTS ${gso_figure_style_header})
  file(READ ${gso_figure_style_header} gso_figure_style_old)
endif()
if(NOT "${gso_figure_style_old}" STREQUAL "${gso_figure_style_text}")
  file(WRITE ${gso_figure_style_header} "${gso_figure_style_text}")
endif()
target_include_directories(gso_experiment PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
