gso_test(campaign_test
  SOURCES batch_test.cpp sweep_test.cpp
  LIBS gso_campaign gso_run GTest::gmock LABEL unit
  SLOW "Batch.SigkillLosesOnlyTheRunsInFlight" "Batch.AShardKilledAndRerunCompletes")
