# One test executable per module; each test file mirrors a source file (GUIDE.md habit 7).
include(GoogleTest)
function(gso_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE GSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             GSO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# A module's tests are built when the module is (render/ is optional: see GSO_WITH_RENDER).
foreach(module core scene control physics experiment render)
  if(TARGET gso_${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(app)
add_subdirectory(install)
