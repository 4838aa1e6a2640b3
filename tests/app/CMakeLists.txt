# End-to-end tests of the gso executable: they run it as a user would and check files and messages.
gso_test(app_test SOURCES cli_test.cpp columns_test.cpp LIBS nlohmann_json::nlohmann_json GTest::gmock)
add_dependencies(app_test gso)
target_compile_definitions(app_test PRIVATE GSO_EXE="$<TARGET_FILE:gso>")
