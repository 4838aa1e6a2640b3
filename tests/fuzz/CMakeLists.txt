gso_test(fuzz_test SOURCES fuzz_test.cpp LIBS GTest::gmock nlohmann_json::nlohmann_json LABEL fuzz)
add_dependencies(fuzz_test gso)
target_compile_definitions(fuzz_test PRIVATE GSO_EXE="$<TARGET_FILE:gso>")
