# One run: the sensorimotor loop between a robot and a controller, its record (trace.csv, meta.json), replay
# of a sensor file, and filming a run. The one module that sees physics, control and the renderer together; it
# films through the video module's interface (render/video_api.h), never linking the renderer itself.
add_library(gso_run STATIC
  golden_scenes.cpp
  loop.cpp
  record.cpp
  replay.cpp
  run.cpp
  scenes.cpp
  video.cpp
)
gso_module_headers(gso_run run ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gso_run
  PUBLIC gso_store gso_scene gso_render_api gso_core fmt::fmt  # record.h formats rows with fmt; video.h films
                                                                # through render/video_api.h
  PRIVATE gso_physics gso_control)
