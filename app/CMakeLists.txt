add_library(falconry_app STATIC
  config.cpp
  kin_command.cpp
  run_command.cpp
)
target_link_libraries(falconry_app
  PUBLIC falconry_scenes falconry_engine falconry_devices
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::TOMLPP)

add_executable(falconry main.cpp)
target_link_libraries(falconry PRIVATE falconry_app CLI11::CLI11)
