set(gso_version_header ${CMAKE_BINARY_DIR}/generated/core/version.h)
add_custom_target(gso_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in
          -DOUT=${gso_version_header} -DPROJECT_VERSION=${PROJECT_VERSION}
          "-DGSO_SIMBODY_BUILD=${GSO_SIMBODY_BUILD}" -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${gso_version_header}
  COMMENT "git description for version.h"
  VERBATIM)
add_library(gso_core STATIC atomic_file.cpp file_digest.cpp file_lock.cpp interrupt.cpp names.cpp process.cpp progress.cpp
  state_io.cpp
  quote.cpp
  workers.cpp)
gso_module_headers(gso_core core ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(gso_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gso_core PUBLIC Eigen3::Eigen PRIVATE fmt::fmt Threads::Threads)
add_dependencies(gso_core gso_version)
