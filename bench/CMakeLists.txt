add_executable(falcon_bench falcon_bench.cpp)
target_link_libraries(falcon_bench PRIVATE falconry_devices benchmark::benchmark)
