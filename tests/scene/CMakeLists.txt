gso_test(scene_test SOURCES param_table_test.cpp scene_params_test.cpp LIBS gso_scene LABEL unit)
