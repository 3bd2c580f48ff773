# The real hand over SocketCAN and the hand emulator; implements HandBackend.
graspctl_library(drivers
  DEPENDS graspctl::controller)
