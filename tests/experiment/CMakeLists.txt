gso_test(experiment_test SOURCES batch_test.cpp csv_test.cpp run_dirs_test.cpp stats_test.cpp LIBS gso_experiment)
