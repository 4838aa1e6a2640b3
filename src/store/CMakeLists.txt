# What gso keeps on disk and how it reads it back: the CSV and JSON readers, run-directory names, provenance,
# the statistics of summaries. Below run, campaign and paper; it sees no physics, controller or renderer.
add_library(gso_store STATIC
  csv.cpp
  json_file.cpp
  metrics.cpp
  provenance.cpp
  paper_record.cpp
  records.cpp
  run_dirs.cpp
  stats.cpp
)
gso_module_headers(gso_store store ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_store
  PUBLIC gso_scene gso_core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt Boost::headers)
