add_executable(gso main.cpp)
target_link_libraries(gso PRIVATE gso_paper gso_campaign gso_run gso_store gso_scene gso_render_api gso_core CLI11::CLI11
                                  fmt::fmt)
# gso films through the video module, which it loads only to film: building gso builds the module, so that the
# two always come from the same sources (render/video_module.h refuses a module of other sources).
add_dependencies(gso gso_video)
set_target_properties(gso PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# gso finds its scenes relative to its own executable, so an installed tree can be moved: the path from the
# bin directory to the scenes is compiled in, relative. In the build tree a file beside the binary names the
# source tree instead (scenes/, tests/golden); it is not installed.
include(GNUInstallDirs)
set(gso_scenes_install_dir ${CMAKE_INSTALL_DATADIR}/gso/scenes)
file(RELATIVE_PATH gso_scenes_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${gso_scenes_install_dir})
file(RELATIVE_PATH gso_video_module_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${GSO_VIDEO_MODULE_INSTALL_DIR}/gso-video.so)
target_compile_definitions(gso PRIVATE GSO_INSTALLED_SCENES_FROM_BIN="${gso_scenes_from_bin}"
                                       GSO_VIDEO_MODULE_FROM_BIN="${gso_video_module_from_bin}")
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/gso-source-tree CONTENT "${PROJECT_SOURCE_DIR}\n")

install(TARGETS gso RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${gso_scenes_install_dir} FILES_MATCHING PATTERN "*.yaml")
