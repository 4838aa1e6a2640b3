# Tests of render/. The GL-free ones always build; those that need pixels from llvmpipe only with OSMesa.
gso_test(gso_render_tests
  SOURCES camera_test.cpp frame_renderer_test.cpp mesh_test.cpp overlay_test.cpp text_test.cpp
          render_params_test.cpp video_encoder_test.cpp video_interface_test.cpp golden_test_util.cpp
  LIBS gso_render gso_run LABEL render)
if(GSO_WITH_OSMESA)
  gso_test(gso_render_gl_tests
    SOURCES osmesa_renderer_test.cpp golden_test_util.cpp
    LIBS gso_render gso_run LABEL render)
endif()
