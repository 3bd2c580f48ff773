# The real hand over SocketCAN and the hand emulator; implements HandBackend.
graspctl_library(drivers
  SOURCES can_protocol.cpp virtual_bus.cpp socketcan.cpp can_hand_backend.cpp
    hand_emulator.cpp
  DEPENDS graspctl::controller
  PRIVATE_DEPENDS fmt::fmt Threads::Threads)
