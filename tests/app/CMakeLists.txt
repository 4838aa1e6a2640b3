# End-to-end tests of the gso executable: they run it as a user would and check files and messages.
# Those that start it many times, simulate minutes or encode video are `slow`.
gso_test(app_test SOURCES cli_test.cpp columns_test.cpp video_module_test.cpp
  LIBS nlohmann_json::nlohmann_json GTest::gmock LABEL unit
  SLOW "Video.*:Scenes.*:Reproduce.*:Behaviour.*:Replay.*:Failure.*:Run.SameSceneAndSeedGiveAByteIdenticalTrace")
add_dependencies(app_test gso)

# Libraries in the video module's place that are not this gso's module (video_module_test.cpp).
set(gso_other_video_dir ${CMAKE_CURRENT_BINARY_DIR}/other_video_modules)
foreach(variant other-build other-interface no-entry)
  add_library(gso_test_video_${variant} MODULE other_video_module.cpp)
  target_link_libraries(gso_test_video_${variant} PRIVATE gso_render_api)
  set_target_properties(gso_test_video_${variant} PROPERTIES PREFIX "" OUTPUT_NAME ${variant} SUFFIX .so
                                                             LIBRARY_OUTPUT_DIRECTORY ${gso_other_video_dir})
  add_dependencies(app_test gso_test_video_${variant})
endforeach()
target_compile_definitions(gso_test_video_other-build PRIVATE GSO_WITH_ENTRY)
target_compile_definitions(gso_test_video_other-interface PRIVATE GSO_WITH_ENTRY GSO_OTHER_INTERFACE)
target_compile_definitions(app_test PRIVATE GSO_EXE="$<TARGET_FILE:gso>" GSO_OTHER_VIDEO_MODULE_DIR="${gso_other_video_dir}")
