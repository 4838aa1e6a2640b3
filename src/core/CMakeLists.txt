configure_file(version.h.in ${CMAKE_BINARY_DIR}/generated/core/version.h @ONLY)
add_library(gso_core STATIC atomic_file.cpp)
target_include_directories(gso_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gso_core PUBLIC Eigen3::Eigen)
