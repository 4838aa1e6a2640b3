# Many runs: batches (seeds on a thread pool, resumable, sharded, merged), sweeps over a grid of parameters,
# Slurm job scripts. Built on run and store; never sees the paper.
add_library(gso_campaign STATIC
  batch.cpp
  slurm.cpp
  sweep.cpp
)
gso_module_headers(gso_campaign campaign ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_campaign
  PUBLIC gso_run gso_store gso_core  # batch.h takes a run::SceneSource
  PRIVATE gso_scene fmt::fmt)
