gso_test(experiment_test SOURCES batch_test.cpp stats_test.cpp LIBS gso_experiment LABEL unit
  SLOW "Batch.SigkillLosesOnlyTheRunsInFlight")
