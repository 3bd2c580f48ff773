graspctl_test(drivers_tests
  SOURCES can_protocol_test.cpp can_hand_backend_test.cpp hand_emulator_test.cpp
    virtual_bus_test.cpp can_fault_test.cpp can_fault_realtime_test.cpp fault_bench.cpp
  DEPENDS graspctl::drivers graspctl::protocol Threads::Threads)

# On a real kernel CAN bus: vcan_tests runs inside Debian's kernel under qemu (the initramfs
# builder and the runner are in tests/qemu/), never on the host, whose kernel may lack CAN. The
# runner exits 77 (skipped, with the reason) where qemu or the kernel package is missing.
add_executable(vcan_tests vcan_test.cpp vcan_sim_test.cpp)
target_link_libraries(vcan_tests PRIVATE graspctl::drivers graspctl::sim graspctl::trials Threads::Threads
  graspctl_test_options
  GTest::gtest GTest::gtest_main)
add_test(NAME drivers_qemu_vcan
  COMMAND "${PROJECT_SOURCE_DIR}/tests/qemu/run-qemu-test.sh" "$<TARGET_FILE:vcan_tests>"
    --gtest_color=no)
set_tests_properties(drivers_qemu_vcan PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS "integration;qemu"
  ENVIRONMENT "GRASPCTL_DATA_DIR=${GRASPCTL_DATA_DIR}")

# the runner's choice of accelerator, on a machine played by a stand-in qemu (tests/qemu/fake/):
# a KVM that hangs the guest falls back to TCG and still runs the program on the guest's vcan0
foreach(qemu_case kvm-hangs nothing-starts no-kvm forced-kvm bad-accel)
  add_test(NAME qemu_runner_${qemu_case}
    COMMAND "${PROJECT_SOURCE_DIR}/tests/qemu/test-run-qemu-test.sh" ${qemu_case}
      "$<TARGET_FILE:vcan_tests>" --gtest_color=no --gtest_filter=Vcan.FdAndClassicFramesCrossTheKernelBus)
  set_tests_properties(qemu_runner_${qemu_case} PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS "integration;qemu")
endforeach()

graspctl_test(drivers_cli_tests
  SOURCES hand_cli_test.cpp
  DEPENDS graspctl_test_support
  LABELS integration)
