add_library(falconry_scenes STATIC
  virtual_wall.cpp
  scene.cpp
  wall_scene.cpp
  ball_beam.cpp
  tissue.cpp
  slave_arm.cpp
  needle.cpp
)
target_link_libraries(falconry_scenes PUBLIC falconry_engine falconry_render)
