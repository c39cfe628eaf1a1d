add_library(falconry_scenes STATIC
  scene.cpp
  registry.cpp
  wall/virtual_wall.cpp
  wall/wall_scene.cpp
  wall/zwidth_probe.cpp
  ball_beam/ball_beam_config.cpp
  ball_beam/ball_beam.cpp
  ball_beam/ball_beam_player.cpp
  needle/tissue.cpp
  needle/slave_arm.cpp
  needle/needle_config.cpp
  needle/needle.cpp
  needle/needle_player.cpp
  teleop/teleop_scene.cpp
  teleop/remote_scenes.cpp
)
target_link_libraries(falconry_scenes PUBLIC falconry_engine falconry_render falconry_net)
