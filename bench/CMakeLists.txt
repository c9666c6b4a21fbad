add_executable(isph_bench_step bench_step.cpp)
target_link_libraries(isph_bench_step PRIVATE isph_core)
target_compile_definitions(isph_bench_step PRIVATE ISPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
