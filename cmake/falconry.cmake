# Shared compile settings and the one helper that registers a test.

add_library(falconry_warnings INTERFACE)
target_compile_options(falconry_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor> -Wcast-qual -Wformat=2
  -Wimplicit-fallthrough -Wmissing-declarations -Werror)
target_include_directories(falconry_warnings INTERFACE ${PROJECT_SOURCE_DIR})

if(FALCONRY_SANITIZE)
  string(REPLACE "," ";" _falconry_sanitizers "${FALCONRY_SANITIZE}")
  foreach(_s IN LISTS _falconry_sanitizers)
    add_compile_options(-fsanitize=${_s})
    add_link_options(-fsanitize=${_s})
  endforeach()
  if(FALCONRY_NO_SANITIZE)
    # after the -fsanitize= options, which would otherwise turn them back on
    add_compile_options(-fno-sanitize=${FALCONRY_NO_SANITIZE})
  endif()
  add_compile_options(-fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fno-sanitize-recover=all)
endif()

# falconry_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [THREADS] [LONG] [REALTIME])
# Builds one GoogleTest program and registers its tests with ctest. THREADS:
# its tests start threads that share state (a haptic loop, a recorder), so
# ThreadSanitizer runs them too (ctest label "threads"). LONG: its tests take
# ten seconds and more each, much of it waiting on a real clock, so ctest
# starts them first (the short ones fill in around them, not after them).
# REALTIME: its tests run falconry processes whose SCHED_FIFO loops keep a
# real-time link between them, so ctest runs one of them at a time (two such
# pairs on two cores stalled a link past its deadline), beside the others.
function(falconry_add_test)
  cmake_parse_arguments(T "THREADS;LONG;REALTIME" "NAME" "SOURCES;LIBS" ${ARGN})
  set(_labels "")
  if(T_THREADS)
    set(_labels LABELS threads)
  endif()
  set(_cost "")
  if(T_LONG)
    set(_cost COST 1000)
  endif()
  set(_lock "")
  if(T_REALTIME)
    set(_lock RESOURCE_LOCK falconry_realtime_pair)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} falconry_warnings GTest::gmock GTest::gtest_main)
  # a test's own files at -O1 in a Release build: they drive the libraries,
  # which keep the build's -O3, and -O3's code for GoogleTest's and gmock's
  # macros was a third of a test file's compile (23 s against 15)
  target_compile_options(${T_NAME} PRIVATE $<$<CONFIG:Release>:-O1>)
  # and compiled a few files to a unit in every build: GoogleTest's, gmock's
  # and Eigen's headers parsed once a unit, not once a file (build/'s tests:
  # 200 s of compile against 545 a file at a time); the libraries and the
  # program still compile file by file in build/, so a missing include in
  # them still fails there
  set_target_properties(${T_NAME} PROPERTIES UNITY_BUILD ON)
  target_compile_definitions(${T_NAME} PRIVATE
    FALCONRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FALCONRY_BINARY="$<TARGET_FILE:falconry>")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "FALCONRY_TEST=1" TIMEOUT 300 ${_labels} ${_cost} ${_lock})
endfunction()
