add_executable(gso main.cpp)
target_link_libraries(gso PRIVATE gso_experiment gso_scene gso_render CLI11::CLI11)
target_compile_definitions(gso PRIVATE GSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(gso PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
