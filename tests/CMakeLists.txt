include(GoogleTest)

falconry_add_test(NAME core_test SOURCES core/clock_test.cpp core/rotation_test.cpp LIBS falconry_core)

falconry_add_test(NAME falcon_kinematics_test SOURCES devices/falcon_kinematics_test.cpp LIBS falconry_devices)
falconry_add_test(NAME dual_falcon_test SOURCES devices/dual_falcon_test.cpp LIBS falconry_devices)
falconry_add_test(NAME falcon_wrist_test SOURCES devices/falcon_wrist_test.cpp LIBS falconry_devices)
falconry_add_test(NAME composite_mapping_test SOURCES devices/composite_mapping_test.cpp LIBS falconry_devices)
falconry_add_test(NAME wrist_protocol_test SOURCES devices/wrist_protocol_test.cpp LIBS falconry_devices)
falconry_add_test(NAME wrist_driver_test SOURCES devices/wrist_driver_test.cpp LIBS falconry_engine)
falconry_add_test(NAME falcon_protocol_test SOURCES devices/falcon_protocol_test.cpp LIBS falconry_devices)
falconry_add_test(NAME falcon_firmware_test SOURCES devices/falcon_firmware_test.cpp LIBS falconry_engine)
falconry_add_test(NAME falcon_driver_test SOURCES devices/falcon_driver_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME engine_test
  SOURCES engine/haptic_loop_test.cpp engine/loop_statistics_test.cpp engine/safety_test.cpp engine/plot_test.cpp engine/workspace_scaling_test.cpp engine/exchange_test.cpp engine/recorder_test.cpp engine/teleoperation_test.cpp engine/physics_world_test.cpp
  LIBS falconry_engine)
falconry_add_test(NAME haptic_runtime_test SOURCES engine/haptic_runtime_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME no_allocation_test SOURCES engine/no_allocation_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME virtual_wall_test SOURCES scenes/virtual_wall_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME app_test
  SOURCES app/kin_command_test.cpp app/config_test.cpp app/device_config_test.cpp app/cli_test.cpp
  LIBS falconry_app nlohmann_json::nlohmann_json)
target_compile_definitions(app_test PRIVATE FALCONRY_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

if(FALCONRY_FUZZ)
  # the code under test is compiled into the target so it carries the coverage instrumentation
  add_executable(falcon_parser_fuzz fuzz/falcon_parser_fuzz.cpp ${PROJECT_SOURCE_DIR}/devices/falcon_protocol.cpp)
  target_compile_options(falcon_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(falcon_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(falcon_parser_fuzz PRIVATE falconry_warnings)
  add_test(NAME falcon_parser_fuzz COMMAND falcon_parser_fuzz -max_total_time=20 -seed=1)
endif()
falconry_add_test(NAME render_test SOURCES render/render_test.cpp render/mesh_test.cpp LIBS falconry_render)
falconry_add_test(NAME session_test SOURCES app/session_test.cpp LIBS falconry_app)
# the window test runs alone: a real window, a real X server and xdotool's timing
add_executable(window_test app/window_test.cpp)
target_link_libraries(window_test PRIVATE PkgConfig::STB falconry_warnings GTest::gtest_main)
target_compile_definitions(window_test PRIVATE FALCONRY_BINARY="$<TARGET_FILE:falconry>")
add_test(NAME XvfbWindow.AGainTypedIntoThePanelReachesTheHapticThreadAndEscExitsAtZeroForce COMMAND window_test)
set_tests_properties(XvfbWindow.AGainTypedIntoThePanelReachesTheHapticThreadAndEscExitsAtZeroForce
  PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
falconry_add_test(NAME ball_beam_test SOURCES scenes/ball_beam_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME tissue_test SOURCES scenes/tissue_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME slave_arm_test SOURCES scenes/slave_arm_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME needle_test SOURCES scenes/needle_test.cpp LIBS falconry_scenes)
falconry_add_test(NAME needle_experiment_test SOURCES app/needle_experiment_test.cpp LIBS falconry_app)
