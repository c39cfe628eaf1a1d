# Pure math and codecs first: they touch neither USB nor clocks.
add_library(falconry_devices STATIC
  falcon_model.cpp
  falcon_kinematics.cpp
  falcon_protocol.cpp
  wrist_protocol.cpp
  falcon_firmware.cpp
  falcon_driver.cpp
  falcon_mechanism.cpp
  falcon_emulator.cpp
  scripted_hand.cpp
  dual_falcon.cpp
  falcon_wrist.cpp
  composite_mapping.cpp
  haptic_device.cpp
  wrist_emulator.cpp
  wrist_driver.cpp
  usb_bulk_pipe.cpp
  ftdi_transport.cpp
  wrist_usb_transport.cpp
)
target_link_libraries(falconry_devices
  PUBLIC falconry_core
  PRIVATE PkgConfig::LIBFTDI PkgConfig::LIBUSB)
