gso_test(control_test
  SOURCES homeokinetic_test.cpp noise_test.cpp reward_test.cpp rotation_test.cpp
  LIBS gso_control LABEL unit)
