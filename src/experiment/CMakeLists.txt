# The loop, recorders and outputs: the one module that sees physics, control and scene together.
add_library(gso_experiment STATIC
  analysis.cpp
  batch.cpp
  csv.cpp
  figures.cpp
  loop.cpp
  progress.cpp
  replay.cpp
  report.cpp
  reproduce.cpp
  run.cpp
  run_dirs.cpp
  stats.cpp
  video.cpp
)
target_link_libraries(gso_experiment
  PUBLIC gso_scene nlohmann_json::nlohmann_json  # report.h takes a summary as JSON
  PRIVATE gso_physics gso_control gso_render fmt::fmt)
