gso_test(run_test
  SOURCES record_test.cpp robot_seam_test.cpp run_test.cpp
  LIBS gso_run gso_physics gso_render GTest::gmock LABEL unit)
