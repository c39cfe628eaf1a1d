pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# Debian's ImGui OpenGL 3 backend source, built with our GL loader (see imgui_opengl3.cpp)
set(FALCONRY_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${FALCONRY_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "ImGui's backend sources are missing from ${FALCONRY_IMGUI_BACKENDS}. "
    "Reinstall libimgui-dev (apt-get install --reinstall libimgui-dev); if your dpkg excludes "
    "/usr/share/doc (as minimal container images do), allow that folder for this package first.")
endif()
add_library(falconry_imgui_gl3 STATIC imgui_opengl3.cpp)
target_include_directories(falconry_imgui_gl3 PRIVATE ${PROJECT_SOURCE_DIR} /usr/include/imgui/backends)
target_compile_definitions(falconry_imgui_gl3 PRIVATE
  FALCONRY_IMGUI_OPENGL3_SOURCE="${FALCONRY_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp")
target_link_libraries(falconry_imgui_gl3 PUBLIC PkgConfig::IMGUI)

add_library(falconry_app STATIC
  toml_reader.cpp
  config.cpp
  device_config.cpp
  kin_command.cpp
  run_command.cpp
  device_rig.cpp
  session.cpp
  presets.cpp
  scene_params.cpp
  params_command.cpp
  experiment_command.cpp
  needle_experiment.cpp
  teleop_delay.cpp
  teleop_command.cpp
  zwidth_demo.cpp
  coupling_demo.cpp
  torque_display_demo.cpp
  demo_command.cpp
  demo_runs.cpp
  guided_wall.cpp
  panel.cpp
  mouse_drag.cpp
  feel_matrix.cpp
  headless_command.cpp
  window_app.cpp
  frame.cpp
  glfw_platform.cpp
  offscreen_platform.cpp
)
target_include_directories(falconry_app PUBLIC /usr/include/imgui/backends)
target_link_libraries(falconry_app
  PUBLIC falconry_scenes falconry_render falconry_engine falconry_devices falconry_imgui_gl3 PkgConfig::IMGUI
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::TOMLPP PkgConfig::GLFW)
# where the shipped assets are: the source tree (Falconry runs from its build)
target_compile_definitions(falconry_app PRIVATE FALCONRY_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(falconry main.cpp)
target_link_libraries(falconry PRIVATE falconry_app CLI11::CLI11)
