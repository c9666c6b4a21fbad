add_executable(isph_bench_step bench_step.cpp)
target_link_libraries(isph_bench_step PRIVATE isph_core)
target_compile_definitions(isph_bench_step PRIVATE ISPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
add_executable(isph_bench_gnn bench_gnn.cpp)
target_link_libraries(isph_bench_gnn PRIVATE isph_core)
add_executable(isph_bench_scaling bench_scaling.cpp)
target_link_libraries(isph_bench_scaling PRIVATE isph_core)
target_compile_definitions(isph_bench_scaling PRIVATE ISPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases"
  ISPH_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
