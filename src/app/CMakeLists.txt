add_executable(gso main.cpp)
target_link_libraries(gso PRIVATE gso_experiment gso_scene CLI11::CLI11)
set_target_properties(gso PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
