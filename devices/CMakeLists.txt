# Two targets. falconry_device_math: kinematics, wrench mappings and byte
# codecs, pure functions on core and Eigen that touch neither USB nor clocks,
# so they build, test and fuzz alone. falconry_devices: the drivers, the
# firmware handshake, the transports (libftdi, libusb) and the emulators.
add_library(falconry_device_math STATIC
  falcon/falcon_model.cpp
  falcon/falcon_kinematics.cpp
  falcon/falcon_protocol.cpp
  wrist/wrist_protocol.cpp
  wrist/wrist_kinematics.cpp
  composite/dual_falcon.cpp
  composite/falcon_wrist.cpp
  composite/composite_mapping.cpp
)
target_link_libraries(falconry_device_math PUBLIC falconry_core)
if(FALCONRY_FUZZ)
  # the fuzzers' code under test carries their coverage instrumentation
  target_compile_options(falconry_device_math PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endif()

add_library(falconry_devices STATIC
  falcon/falcon_firmware.cpp
  falcon/falcon_driver.cpp
  haptic_device.cpp
  falcon/falcon_device.cpp
  wrist/wrist_driver.cpp
  wrist/wrist_emulator.cpp
  composite/dual_falcon_device.cpp
  composite/falcon_wrist_device.cpp
  transport/usb_bulk_pipe.cpp
  transport/ftdi_transport.cpp
  transport/wrist_usb_transport.cpp
  emulation/falcon_mechanism.cpp
  emulation/falcon_emulator.cpp
  emulation/scripted_hand.cpp
  emulation/operator_hand.cpp
  emulation/hand_probe.cpp
)
target_link_libraries(falconry_devices
  PUBLIC falconry_device_math
  PRIVATE PkgConfig::LIBFTDI PkgConfig::LIBUSB)
