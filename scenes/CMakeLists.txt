add_library(falconry_scenes STATIC
  wall/virtual_wall.cpp
  scene.cpp
  wall/wall_scene.cpp
  ball_beam/ball_beam.cpp
  needle/tissue.cpp
  needle/slave_arm.cpp
  needle/needle.cpp
)
target_link_libraries(falconry_scenes PUBLIC falconry_engine falconry_render)
