gso_test(paper_test
  SOURCES analysis_test.cpp barrel_study_test.cpp report_test.cpp sphere_study_test.cpp
  LIBS gso_paper gso_campaign gso_run GTest::gmock LABEL unit)
