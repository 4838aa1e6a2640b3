gso_test(physics_test SOURCES robot_test.cpp motor_sign_test.cpp impulse_solver_test.cpp servo_test.cpp robot_state_test.cpp
         LIBS gso_physics LABEL physics
         SLOW "*NeverGainsEnergy:*TheSineDriveRollsAtTheSameSpeedAtAnyStep")
