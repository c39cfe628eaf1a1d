add_library(falconry_engine STATIC
  loop_statistics.cpp
  haptic_loop.cpp
  safety.cpp
  plot.cpp
  workspace_scaling.cpp
  virtual_fixture.cpp
  snapshot.cpp
  recorder.cpp
  teleoperation.cpp
  teleop_channel.cpp
  link_impairment.cpp
  physics_world.cpp
  haptic_runtime.cpp
  passivity_observer.cpp
)
target_link_libraries(falconry_engine PUBLIC falconry_devices Threads::Threads PRIVATE PkgConfig::STB PkgConfig::BULLET)

add_subdirectory(render)
add_subdirectory(net)
