graspctl_test(drivers_tests
  SOURCES can_protocol_test.cpp can_hand_backend_test.cpp hand_emulator_test.cpp
  DEPENDS graspctl::drivers Threads::Threads)
