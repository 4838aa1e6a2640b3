# render/: everything that turns a GL-free SceneDescription into pixels, overlays and video.
# Never depends on Simbody or the controller (GUIDE.md, "Modules and who may include whom").

add_library(gso_render STATIC
  camera.cpp
  frame_renderer.cpp
  golden.cpp
  mesh.cpp
  overlay.cpp
  text.cpp
  render_params.cpp
  video_encoder.cpp)
gso_module_headers(gso_render render ${CMAKE_CURRENT_SOURCE_DIR})
gso_params_header(gso_render_params render ${CMAKE_CURRENT_SOURCE_DIR}/render_params.h)
target_link_libraries(gso_render PUBLIC gso_core ${OpenCV_LIBS} PRIVATE PkgConfig::LIBAV Threads::Threads)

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
