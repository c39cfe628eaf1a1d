# One test program per library layer (core, device math, devices, engine,
# render, scenes, app), their sources mirroring the sources folder by folder.
include(GoogleTest)

# the layer rule: no folder includes from a folder above it
add_test(NAME LayerRule.NoFolderIncludesFromAHigherLayer COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layers)
add_test(NAME LayerRule.ABadIncludeIsCaught COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layers --self-test)

falconry_add_test(NAME core_test THREADS
  SOURCES core/clock_test.cpp core/rotation_test.cpp core/exchange_test.cpp core/text_test.cpp
  LIBS falconry_core Threads::Threads)

falconry_add_test(NAME device_math_test
  SOURCES devices/falcon/falcon_kinematics_test.cpp devices/falcon/falcon_protocol_test.cpp
          devices/wrist/wrist_protocol_test.cpp devices/wrist/wrist_kinematics_test.cpp
          devices/composite/dual_falcon_test.cpp devices/composite/falcon_wrist_test.cpp
          devices/composite/composite_mapping_test.cpp
  LIBS falconry_device_math)
falconry_add_test(NAME devices_test
  SOURCES devices/falcon/falcon_firmware_test.cpp devices/falcon/falcon_driver_test.cpp
          devices/wrist/wrist_driver_test.cpp
  LIBS falconry_scenes)

falconry_add_test(NAME engine_test THREADS
  SOURCES engine/haptic_loop_test.cpp engine/loop_statistics_test.cpp engine/safety_test.cpp engine/plot_test.cpp
          engine/workspace_scaling_test.cpp engine/recorder_test.cpp engine/teleoperation_test.cpp
          engine/physics_world_test.cpp engine/haptic_runtime_test.cpp engine/virtual_fixture_test.cpp
          engine/passivity_observer_test.cpp engine/teleop_channel_test.cpp
  LIBS falconry_scenes)
# the DDS layer: the wire's bytes, and two processes over loopback
falconry_add_test(NAME net_test THREADS
  SOURCES engine/net/dds_wire_test.cpp engine/net/dds_link_test.cpp
  LIBS falconry_net falconry_msgs)

# two falconry processes, the two ends of a link (not under the sanitizers'
# programs: their slowdown would be the link's delay)
falconry_add_test(NAME teleop_process_test SOURCES app/teleop_process_test.cpp LIBS Threads::Threads LONG REALTIME)

# its own program: it replaces malloc to count what a tick allocates
falconry_add_test(NAME no_allocation_test SOURCES engine/no_allocation_test.cpp LIBS falconry_app)
falconry_add_test(NAME render_test SOURCES render/render_test.cpp render/mesh_test.cpp LIBS falconry_render)

falconry_add_test(NAME scenes_test
  SOURCES scenes/wall/virtual_wall_test.cpp scenes/ball_beam/ball_beam_test.cpp scenes/needle/tissue_test.cpp
          scenes/needle/slave_arm_test.cpp scenes/needle/needle_test.cpp
  LIBS falconry_scenes)

falconry_add_test(NAME app_test THREADS
  SOURCES app/kin_command_test.cpp app/config_test.cpp app/device_config_test.cpp app/cli_test.cpp
          app/session_test.cpp app/presets_test.cpp app/headless_command_test.cpp app/experiment_command_test.cpp
          app/mouse_player_test.cpp app/mouse_drag_test.cpp app/needle_experiment_test.cpp app/scene_params_test.cpp
          app/zwidth_demo_test.cpp app/panel_test.cpp app/coupling_demo_test.cpp
          app/torque_display_demo_test.cpp app/guided_wall_test.cpp app/teleop_delay_test.cpp
  LIBS falconry_app nlohmann_json::nlohmann_json)
target_compile_definitions(app_test PRIVATE FALCONRY_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

# the closed-loop check: 36 runs of 20 simulated seconds (not under the sanitizers, whose
# slowdown would take minutes; the sessions' threads are checked there by app_test)
falconry_add_test(NAME feel_test SOURCES app/feel_test.cpp LIBS falconry_app LONG)
target_compile_definitions(feel_test PRIVATE FALCONRY_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

# the window tests: a real window on a real X server (Xvfb, one of their own)
add_executable(window_test app/window_test.cpp)
target_link_libraries(window_test PRIVATE PkgConfig::STB falconry_warnings GTest::gtest_main)
target_compile_options(window_test PRIVATE $<$<CONFIG:Release>:-O1>)
target_compile_definitions(window_test PRIVATE FALCONRY_BINARY="$<TARGET_FILE:falconry>")
foreach(window_case AGainTypedIntoThePanelReachesTheHapticThreadAndEscExitsAtZeroForce
                    ATeleopMastersWindowRecordsEveryTickWithTheLink)
  add_test(NAME XvfbWindow.${window_case} COMMAND window_test --gtest_filter=XvfbWindow.${window_case})
endforeach()
# xdotool's typing runs alone; the teleop master's window (no xdotool, its
# rows counted, not timed) beside the others, on an X server of its own
set_tests_properties(XvfbWindow.AGainTypedIntoThePanelReachesTheHapticThreadAndEscExitsAtZeroForce
  PROPERTIES RUN_SERIAL TRUE TIMEOUT 300)
set_tests_properties(XvfbWindow.ATeleopMastersWindowRecordsEveryTickWithTheLink PROPERTIES TIMEOUT 300 COST 1000)

if(FALCONRY_FUZZ)
  # falconry_device_math is compiled with the fuzzers' coverage instrumentation
  # (devices/CMakeLists.txt); the code under test from other targets is
  # compiled into its fuzzer, instrumented the same way
  set(_firmware_handshake_fuzz_sources ${PROJECT_SOURCE_DIR}/devices/falcon/falcon_firmware.cpp)
  set(_kin_fuzz_sources ${PROJECT_SOURCE_DIR}/app/kin_command.cpp)
  set(_kin_fuzz_libs nlohmann_json::nlohmann_json)
  set(_kin_fuzz_args -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/kin.dict)
  # every TOML loader, its seeds written by the fuzzer into its corpus folder
  set(_toml_loaders_fuzz_sources ${PROJECT_SOURCE_DIR}/app/toml_reader.cpp ${PROJECT_SOURCE_DIR}/app/config.cpp
      ${PROJECT_SOURCE_DIR}/app/device_config.cpp ${PROJECT_SOURCE_DIR}/app/presets.cpp
      ${PROJECT_SOURCE_DIR}/app/scene_params.cpp)
  set(_toml_loaders_fuzz_libs falconry_scenes PkgConfig::TOMLPP)
  set(_toml_loaders_fuzz_args ${CMAKE_CURRENT_BINARY_DIR}/toml_corpus -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/toml.dict)
  foreach(fuzzer falcon_parser_fuzz wrist_parser_fuzz firmware_handshake_fuzz kin_fuzz toml_loaders_fuzz)
    add_executable(${fuzzer} fuzz/${fuzzer}.cpp ${_${fuzzer}_sources})
    target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${fuzzer} PRIVATE falconry_device_math ${_${fuzzer}_libs})
    add_test(NAME ${fuzzer} COMMAND ${fuzzer} -max_total_time=10 -seed=1 ${_${fuzzer}_args})
  endforeach()
  target_compile_definitions(toml_loaders_fuzz PRIVATE FALCONRY_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
endif()
