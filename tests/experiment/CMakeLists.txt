gso_test(experiment_test SOURCES batch_test.cpp record_test.cpp robot_seam_test.cpp stats_test.cpp
  LIBS gso_experiment gso_physics gso_render)
