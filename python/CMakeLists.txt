# The Python package gso (pybind11, from Debian's pybind11-dev), for Debian's interpreter (/usr/bin/python3, whose
# numpy, pandas and pytest the apt packages provide): built into build/python/gso beside its Python sources, so
# that PYTHONPATH=build/python imports it; `cmake --install build` puts it into the interpreter's site directory
# under the install prefix (README, "Python").
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
include(GNUInstallDirs)
pybind11_add_module(gso_python MODULE bindings.cpp)
set_target_properties(gso_python PROPERTIES OUTPUT_NAME _gso LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/gso)
target_link_libraries(gso_python PRIVATE gso_paper gso_campaign gso_run gso_control gso_physics gso_render_api gso_store
                                         gso_scene gso_core)
add_dependencies(gso_python gso_video)  # Simulation.render() loads it
file(GLOB gso_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gso/*.py)
foreach(f ${gso_python_sources})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/gso/${name} COPYONLY)
endforeach()
set(GSO_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)

# The interpreter's first site directory, relative to its prefix: lib/python3.11/dist-packages on Debian.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import site, sys; p = site.getsitepackages()[0]; print(p.split('/local/', 1)[1] if '/local/' in p else p[len(sys.prefix) + 1:])"
  OUTPUT_VARIABLE gso_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS gso_python LIBRARY DESTINATION ${gso_python_site}/gso)
# The module finds gso-video.so relative to its own file: in the build tree at build/gso-video.so, installed in
# the video module's install directory.
file(RELATIVE_PATH gso_video_from_built ${CMAKE_BINARY_DIR}/python/gso ${CMAKE_BINARY_DIR}/gso-video.so)
file(RELATIVE_PATH gso_video_from_installed ${CMAKE_INSTALL_PREFIX}/${gso_python_site}/gso
     ${CMAKE_INSTALL_PREFIX}/${GSO_VIDEO_MODULE_INSTALL_DIR}/gso-video.so)
# And the shipped scenes: installed in share/gso/scenes; in the build tree, the source tree's, which a file beside the
# built module names (not installed).
file(RELATIVE_PATH gso_scenes_from_installed ${CMAKE_INSTALL_PREFIX}/${gso_python_site}/gso
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/gso/scenes)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/python/gso/gso-source-tree CONTENT "${PROJECT_SOURCE_DIR}\n")
target_compile_definitions(gso_python PRIVATE GSO_VIDEO_MODULE_FROM_BUILT_PACKAGE="${gso_video_from_built}"
                                              GSO_VIDEO_MODULE_FROM_INSTALLED_PACKAGE="${gso_video_from_installed}"
                                              GSO_SCENES_FROM_INSTALLED_PACKAGE="${gso_scenes_from_installed}")
install(FILES ${gso_python_sources} DESTINATION ${gso_python_site}/gso)
