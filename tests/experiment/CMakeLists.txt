gso_test(experiment_test
  SOURCES analysis_test.cpp batch_test.cpp csv_test.cpp record_test.cpp report_test.cpp robot_seam_test.cpp
          run_dirs_test.cpp run_test.cpp sphere_study_test.cpp stats_test.cpp sweep_test.cpp json_file_test.cpp
          workers_test.cpp
  LIBS gso_experiment gso_physics gso_render GTest::gmock LABEL unit
  SLOW "Batch.SigkillLosesOnlyTheRunsInFlight" "Batch.AShardKilledAndRerunCompletes")
