# What every layer uses: clocks, Eigen types, status, filters, rotations,
# images, output files checked before they are opened, text fit to quote. Its interface needs only Eigen and the standard library; the PNG
# writer uses stb inside image.cpp.
add_library(falconry_core STATIC
  clock.cpp
  rotation.cpp
  image.cpp
  output_file.cpp
  text.cpp
)
target_link_libraries(falconry_core PUBLIC Eigen3::Eigen falconry_warnings PRIVATE PkgConfig::STB)
