# End-to-end tests of the gso executable: they run it as a user would and check files and messages.
# Each test starts gso at least once (~1 s here: it loads OpenCV, FFmpeg and Mesa); those that start it many
# times, simulate minutes or encode video are `slow`.
gso_test(app_test SOURCES cli_test.cpp columns_test.cpp LIBS nlohmann_json::nlohmann_json GTest::gmock LABEL unit
  SLOW "Video.*:Scenes.*:Reproduce.*:Behaviour.*:Replay.*:Failure.*:Run.SameSceneAndSeedGiveAByteIdenticalTrace")
add_dependencies(app_test gso)
target_compile_definitions(app_test PRIVATE GSO_EXE="$<TARGET_FILE:gso>")
