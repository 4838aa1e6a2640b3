gso_test(store_test
  SOURCES csv_test.cpp json_file_test.cpp records_test.cpp run_dirs_test.cpp stats_test.cpp
  LIBS gso_store GTest::gmock LABEL unit)
