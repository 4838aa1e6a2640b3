gso_test(core_test SOURCES process_test.cpp atomic_file_test.cpp workers_test.cpp LIBS gso_core GTest::gmock LABEL unit)
