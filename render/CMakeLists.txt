# render/: everything that turns a GL-free SceneDescription into pixels, overlays and video.
# Never depends on Simbody or the controller (CONTRIBUTING.md, "Modules and who may include whom").
#
# Three targets. gso_render_api is what the program links: the interface (video_api.h and the plain types it
# passes), the parameters' checks and the loader of the video module, without GL, OpenCV or FFmpeg. gso_render is
# the renderer, overlay and encoder themselves, for the module and for programs that draw in-process (the tests,
# bench). gso_video is the module, gso-video.so, which the program opens with dlopen only to film.

# The interface's fingerprint (cmake/video_interface.cmake), regenerated whenever one of its headers changes.
set(gso_video_interface_headers video_api.h frame_renderer.h video_writer.h image.h overlay_data.h render_params.h)
# core/error.h too: the module throws its exceptions across the boundary (UserError from a refused setting).
set(gso_video_interface_files ${PROJECT_SOURCE_DIR}/src/core/scene_description.h ${PROJECT_SOURCE_DIR}/src/core/error.h)
foreach(h ${gso_video_interface_headers})
  list(APPEND gso_video_interface_files ${CMAKE_CURRENT_SOURCE_DIR}/${h})
endforeach()
set(gso_video_interface ${CMAKE_BINARY_DIR}/generated/render/video_interface.h)
string(REPLACE ";" "|" gso_video_interface_arg "${gso_video_interface_files}")
add_custom_command(OUTPUT ${gso_video_interface}
  COMMAND ${CMAKE_COMMAND} -DOUT=${gso_video_interface} -DFILES=${gso_video_interface_arg}
          -P ${PROJECT_SOURCE_DIR}/cmake/video_interface.cmake
  DEPENDS ${gso_video_interface_files} ${PROJECT_SOURCE_DIR}/cmake/video_interface.cmake
  COMMENT "Fingerprinting the video module's interface" VERBATIM)
add_custom_target(gso_video_interface DEPENDS ${gso_video_interface})

add_library(gso_render_api STATIC
  golden_data.cpp
  overlay_data.cpp
  render_params.cpp
  video_module.cpp)
gso_module_headers(gso_render_api render ${CMAKE_CURRENT_SOURCE_DIR})
gso_params_header(gso_render_params render ${CMAKE_CURRENT_SOURCE_DIR}/render_params.h)
target_link_libraries(gso_render_api PUBLIC gso_core PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(gso_render_api gso_video_interface)

add_library(gso_render STATIC
  builtin_video_api.cpp
  camera.cpp
  golden.cpp
  mesh.cpp
  overlay.cpp
  renderers.cpp
  text.cpp
  video_encoder.cpp)
target_link_libraries(gso_render PUBLIC gso_render_api gso_core ${OpenCV_LIBS} PRIVATE PkgConfig::LIBAV Threads::Threads)
add_dependencies(gso_render gso_video_interface)

# The module exports gso_video_api alone: the static libraries in it keep their symbols to themselves.
include(GNUInstallDirs)
# Relative to the prefix, as the programs find it from their own files (an absolute libdir is taken as given).
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  file(RELATIVE_PATH gso_libdir ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_LIBDIR})
else()
  set(gso_libdir ${CMAKE_INSTALL_LIBDIR})
endif()
set(GSO_VIDEO_MODULE_INSTALL_DIR ${gso_libdir}/gso CACHE INTERNAL "where gso-video.so is installed, relative to the prefix")
add_library(gso_video MODULE video_module_entry.cpp)
target_link_libraries(gso_video PRIVATE gso_render)
target_link_options(gso_video PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
set_target_properties(gso_video PROPERTIES PREFIX "" OUTPUT_NAME gso-video SUFFIX .so
                                           LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS gso_video LIBRARY DESTINATION ${GSO_VIDEO_MODULE_INSTALL_DIR})

if(GSO_WITH_OSMESA)
  # The GLSL sources stay in shaders/ and are embedded into the library at build time, so a binary runs from
  # anywhere; the custom command re-embeds them whenever one changes. GSO_SHADER_DIR (environment) overrides
  # the embedded copies at run time for shader development without a rebuild.
  get_filename_component(GSO_SHADER_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shaders ABSOLUTE)
  set(gso_shader_files
    common.glsl
    ground.frag.glsl ground.vert.glsl
    scene.frag.glsl scene.vert.glsl
    shadow.frag.glsl shadow.vert.glsl
    sky.frag.glsl sky.vert.glsl
    trail.frag.glsl trail.vert.glsl)
  set(gso_shader_paths "")
  foreach(f ${gso_shader_files})
    list(APPEND gso_shader_paths ${GSO_SHADER_SOURCE_DIR}/${f})
  endforeach()
  set(gso_embedded ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.cpp)
  string(REPLACE ";" "|" gso_shader_arg "${gso_shader_files}")
  add_custom_command(OUTPUT ${gso_embedded}
    COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${GSO_SHADER_SOURCE_DIR} -DSHADERS=${gso_shader_arg}
            -DOUTPUT=${gso_embedded} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
    DEPENDS ${gso_shader_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
            ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    COMMENT "Embedding GLSL shaders" VERBATIM)
  target_sources(gso_render PRIVATE gl_program.cpp osmesa_renderer.cpp ${gso_embedded})
  target_compile_definitions(gso_render PUBLIC GSO_HAVE_OSMESA PRIVATE GL_GLEXT_PROTOTYPES=1)
  target_link_libraries(gso_render PRIVATE PkgConfig::OSMESA)
endif()
