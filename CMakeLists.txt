cmake_minimum_required(VERSION 3.17)
project(gso VERSION 0.1.0 LANGUAGES CXX)

# Simbody 3.7 headers do not compile as C++20 (ambiguous operator== in ContactGeometry.h).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GSO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GSO_BUILD_PYTHON "Build the Python package gso (pybind11)" ON)
# The libraries are linked into the Python module as well as into the gso executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(GSO_BUILD_BENCHMARKS "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# __FILE__ (GSO_CHECK, assert) relative to the tree, so an installed gso holds no path of the machine that
# built it. The build tree is listed last because GCC tries the last map first, and it lies inside the source.
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/= -ffile-prefix-map=${PROJECT_BINARY_DIR}/=)

set(GSO_SANITIZE "" CACHE STRING "Instrument every target with a sanitizer: 'thread' (ThreadSanitizer) or empty")
set_property(CACHE GSO_SANITIZE PROPERTY STRINGS "" thread)
if(GSO_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
elseif(GSO_SANITIZE)
  message(FATAL_ERROR "GSO_SANITIZE = '${GSO_SANITIZE}': expected 'thread' or empty")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Simbody: the release build that scripts/build-simbody makes (asserts off, about 2x faster per physics step;
# toolchain-facts §6) when it is complete, otherwise Debian's libsimbody-dev (asserts on).
set(GSO_SIMBODY_PREFIX "/opt/gso/simbody-3.7-ndebug" CACHE PATH
    "Prefix of a Simbody built with -DNDEBUG by scripts/build-simbody; Debian's Simbody is used when it is absent")
# Found afresh at every configure, so that a build tree follows when the prefix appears or goes.
unset(Simbody_DIR CACHE)
if(EXISTS "${GSO_SIMBODY_PREFIX}/.gso-complete")
  find_package(Simbody REQUIRED PATHS "${GSO_SIMBODY_PREFIX}" NO_DEFAULT_PATH)
  set(GSO_SIMBODY_NDEBUG ON)
  set(GSO_SIMBODY_BUILD "Simbody ${Simbody_VERSION}, -O3 -DNDEBUG (${GSO_SIMBODY_PREFIX})")
  # Its libraries load each other by soname: an RPATH (not RUNPATH) reaches those indirect loads too, so that
  # Debian's copies are never loaded beside them (the two differ in their StateImpl layout).
  get_filename_component(gso_simbody_libdir "${Simbody_LIB_DIR}" ABSOLUTE)
  set(CMAKE_BUILD_RPATH "${gso_simbody_libdir}")
  set(CMAKE_INSTALL_RPATH "${gso_simbody_libdir}")
  add_link_options(-Wl,--disable-new-dtags)
else()
  find_package(Simbody REQUIRED)
  set(GSO_SIMBODY_NDEBUG OFF)
  set(GSO_SIMBODY_BUILD "Simbody ${Simbody_VERSION}, Debian's build (asserts on)")
  message(STATUS "gso: using Debian's Simbody (asserts on); scripts/build-simbody makes the faster release build")
endif()
message(STATUS "gso: physics engine ${GSO_SIMBODY_BUILD}")
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED CONFIG)  # header-only: Boost.Math's Student t for Welch's test (src/store/stats.cpp)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs freetype)
find_package(PkgConfig REQUIRED)
# The video encoder talks to FFmpeg's libraries directly: OpenCV's writer cannot set H.264's preset, rate
# factor or keyframe interval, nor put the MP4 index in front, nor report a failed write.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
option(GSO_WITH_OSMESA "Build the OSMesa (llvmpipe) frame renderer" ON)
if(GSO_WITH_OSMESA)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()

# Each module exposes only its own headers: its include root is a directory under build/include holding one
# link, named after the module, to the module's source directory. A target sees a module's headers only by
# linking it, so the dependency table of CONTRIBUTING.md is what CMake allows; tests/include_rules/check.sh checks the
# rest (the third-party libraries each module may include).
set(GSO_INCLUDE_ROOT ${CMAKE_BINARY_DIR}/include)
function(gso_module_headers target module dir)
  set(root ${GSO_INCLUDE_ROOT}/${module})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${dir} ${root}/${module} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
endfunction()
# An interface target that exposes one plain parameter header of a module, e.g. control/params.h to the
# scene module, which may bind parameters but never sees the controller classes.
function(gso_params_header target module header)
  set(root ${GSO_INCLUDE_ROOT}/${module}_params)
  file(MAKE_DIRECTORY ${root}/${module})
  get_filename_component(name ${header} NAME)
  file(CREATE_LINK ${header} ${root}/${module}/${name} SYMBOLIC)
  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE ${root})
endfunction()

add_subdirectory(src/core)
add_subdirectory(src/scene)
add_subdirectory(src/control)
add_subdirectory(src/physics)
add_subdirectory(render)
add_subdirectory(src/store)
add_subdirectory(src/run)
add_subdirectory(src/campaign)
add_subdirectory(src/paper)
add_subdirectory(src/app)
if(GSO_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(GSO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GSO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
