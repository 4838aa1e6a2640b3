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
