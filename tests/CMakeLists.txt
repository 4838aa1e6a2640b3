# One test executable per module; each test file mirrors a source file (CONTRIBUTING.md, habit 7).
# Every test carries one ctest label: LABEL (unit, physics or render) for the executable's tests, and `slow`
# for those matched by the gtest filter SLOW (patterns joined by ':'), so `ctest -L unit` stays under a
# minute. tests/install adds the label `install`.
include(GoogleTest)
# Each label's timeout, about five times its slowest test here with the 2 cores busy (2026-12-22: unit 20 s, physics
# 0.8 s, render 1.3 s, fuzz 34 s, slow 57 s), so that a hung test fails in minutes, not in ten.
set(GSO_TEST_TIMEOUT_unit 120)
set(GSO_TEST_TIMEOUT_physics 60)
set(GSO_TEST_TIMEOUT_render 60)
set(GSO_TEST_TIMEOUT_fuzz 240)
set(GSO_TEST_TIMEOUT_slow 300)
function(gso_test name)
  cmake_parse_arguments(T "" "LABEL;SLOW" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL MATCHES "^(unit|physics|render|fuzz)$")
    message(FATAL_ERROR "gso_test(${name}): LABEL must be unit, physics, render or fuzz (got '${T_LABEL}')")
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE GSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             GSO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(T_SLOW)
    gtest_discover_tests(${name} TEST_FILTER "-${T_SLOW}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${GSO_TEST_TIMEOUT_${T_LABEL}} LABELS ${T_LABEL})
    gtest_discover_tests(${name} TEST_FILTER "${T_SLOW}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${GSO_TEST_TIMEOUT_slow} LABELS slow)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${GSO_TEST_TIMEOUT_${T_LABEL}} LABELS ${T_LABEL})
  endif()
endfunction()

# A module's tests are built when the module is; the GL tests of render/ only with GSO_WITH_OSMESA.
foreach(module core scene control physics store run campaign paper render)
  if(TARGET gso_${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(app)
add_subdirectory(fuzz)
add_subdirectory(install)

# The include rules of CONTRIBUTING.md on the real tree, and proof that the check catches a violation.
add_test(NAME include_rules COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_rules/check.sh ${PROJECT_SOURCE_DIR})
add_test(NAME include_rules_catch_a_violation
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_rules/check.sh ${CMAKE_CURRENT_SOURCE_DIR}/include_rules/fixture)
set_tests_properties(include_rules_catch_a_violation PROPERTIES
  PASS_REGULAR_EXPRESSION "src/control/violation.h:4:physics/robot.h: .*\nsrc/scene/violation.cpp:3:control/homeokinetic.h: .*\nsrc/store/violation.h:4:run/record.h: .*\nsrc/app/violation.cpp:3:render/video_encoder.h: the program loads the renderer as the video module.*\nsrc/campaign/violation.cpp:3:paper/report.h: campaign never includes paper"
  FAIL_REGULAR_EXPRESSION "violation.cpp:2:|violation.h:3:")
set_tests_properties(include_rules include_rules_catch_a_violation PROPERTIES LABELS unit)

# Every metric is named only in the metric table (src/store/metrics.cpp).
add_test(NAME metric_names COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/store/metric_names.sh $<TARGET_FILE:gso> ${PROJECT_SOURCE_DIR})
set_tests_properties(metric_names PROPERTIES LABELS unit)

# The code follows .clang-format (scripts/format rewrites it).
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/format --check)
set_tests_properties(format PROPERTIES LABELS unit)

# Sweeps through a real single-node Slurm (scripts/slurm-local), compared with the same sweep run locally.
add_test(NAME slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:gso> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 180)

# The Python package (python/gso) under pytest, with build/python on its path: reading runs, batches and sweeps,
# gso.run/batch/sweep against the command line.
if(TARGET gso_python)
  add_test(NAME python COMMAND ${GSO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GSO_EXE=$<TARGET_FILE:gso>;GSO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# A small reproduction's report.html, copied elsewhere and opened in headless Chromium: every figure loads, every
# video decodes, no link is broken (tests/browser/report_browser_test.py). The screenshot is build/browser/report.png.
add_test(NAME browser COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.py
                              $<TARGET_FILE:gso> ${CMAKE_BINARY_DIR}/browser/report.png)
set_tests_properties(browser PROPERTIES LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 240)
