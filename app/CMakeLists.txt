add_library(falconry_app STATIC
  toml_reader.cpp
  config.cpp
  device_config.cpp
  kin_command.cpp
  run_command.cpp
)
target_link_libraries(falconry_app
  PUBLIC falconry_scenes falconry_engine falconry_devices
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::TOMLPP)
# where the shipped assets are: the source tree (Falconry runs from its build)
target_compile_definitions(falconry_app PRIVATE FALCONRY_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(falconry main.cpp)
target_link_libraries(falconry PRIVATE falconry_app CLI11::CLI11)
