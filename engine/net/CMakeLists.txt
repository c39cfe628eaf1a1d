# The network transport: Cyclone DDS, the only code that touches it. The
# message types are generated from IDL by Cyclone's idlc (C), into a library
# of their own (generated code, built without the project's warnings).
idlc_generate(TARGET falconry_msgs_idl
  FILES idl/ros_messages.idl idl/falconry_messages.idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
  DEFAULT_EXTENSIBILITY final)
add_library(falconry_msgs STATIC)
# PRIVATE: the generated sources are compiled here alone, not into whatever links this
target_link_libraries(falconry_msgs PRIVATE falconry_msgs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(falconry_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

add_library(falconry_net STATIC
  dds_link.cpp
)
target_link_libraries(falconry_net PUBLIC falconry_engine PRIVATE falconry_msgs)
