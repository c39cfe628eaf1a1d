add_library(falconry_scenes STATIC
  virtual_wall.cpp
)
target_link_libraries(falconry_scenes PUBLIC falconry_engine)
