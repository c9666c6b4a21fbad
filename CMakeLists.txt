cmake_minimum_required(VERSION 3.20)
project(isph VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# -march is left generic on purpose: results must be bit-identical on every machine CI may use.
# -fno-math-errno and -fno-trapping-math change no result (IEEE rounding, no contraction, no
# reassociation): they let loops with sqrt and guarded divisions vectorise.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -fno-math-errno -fno-trapping-math")

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
# OpenBLAS by name (not the generic libblas alternative): the GNN inference engine sets its thread
# count, and the reference BLAS is 10x slower on its GEMMs.
find_library(OPENBLAS_LIBRARY NAMES openblas REQUIRED)
find_path(CBLAS_INCLUDE_DIR NAMES cblas.h PATH_SUFFIXES x86_64-linux-gnu REQUIRED)
find_package(Torch REQUIRED)
# hypre's BoomerAMG for [solver] linear_solver = "amg". Debian builds hypre on MPI: a run is one
# rank, and MPI starts only when a case asks for AMG.
find_package(MPI REQUIRED COMPONENTS C)
find_path(HYPRE_INCLUDE_DIR NAMES HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY NAMES HYPRE REQUIRED)

add_library(isph_core STATIC
  src/core/kernel.cpp
  src/core/neighbour_search.cpp
  src/core/particles.cpp
  src/physics/pair_geometry.cpp
  src/physics/free_surface.cpp
  src/physics/wall_mirror.cpp
  src/physics/wall_wetness.cpp
  src/physics/conventional_operators.cpp
  src/physics/quadratic_fit_operators.cpp
  src/physics/shifting.cpp
  src/physics/viscosity.cpp
  src/physics/wall_contact.cpp
  src/pressure/sparse_matrix.cpp
  src/pressure/krylov.cpp
  src/pressure/ppe_assembly.cpp
  src/pressure/amg_preconditioner.cpp
  src/pressure/ppe_solver.cpp
  src/pressure/coarse_correction.cpp
  src/pressure/gnn/bf16_dense.cpp
  src/pressure/gnn/gnn_model.cpp
  src/pressure/gnn/gnn_graph.cpp
  src/pressure/gnn/gnn_inference.cpp
  src/pressure/gnn/gnn_pressure.cpp
  src/cases/case_config.cpp
  src/cases/case_schema.cpp
  src/cases/scene_builder.cpp
  src/cases/body_motion.cpp
  src/geometry/solids.cpp
  src/io/vtk_writer.cpp
  src/io/csv_writer.cpp
  src/io/checkpoint.cpp
  src/io/hdf5_file.cpp
  src/io/model_file.cpp
  src/dataset/sweep_spec.cpp
  src/dataset/trajectory.cpp
  src/dataset/dataset_file.cpp
  src/app/generate_command.cpp
  src/app/model_command.cpp
  src/sim/simulation.cpp
  src/sim/observers.cpp
  src/sim/reference_solution.cpp
  src/app/run_command.cpp
  src/app/run_analysis.cpp
  src/app/progress.cpp
  src/analysis/sloshing_linear.cpp
  src/analysis/solitary_wave.cpp
)
target_include_directories(isph_core PUBLIC src ${HDF5_INCLUDE_DIRS} ${CBLAS_INCLUDE_DIR})
target_include_directories(isph_core SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
set_source_files_properties(src/pressure/amg_preconditioner.cpp PROPERTIES
  COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
target_compile_definitions(isph_core PUBLIC ISPH_VERSION="${PROJECT_VERSION}")
target_compile_options(isph_core PRIVATE -Wall -Wextra)
target_link_libraries(isph_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen tomlplusplus::tomlplusplus
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES} ${OPENBLAS_LIBRARY}
  ${HYPRE_LIBRARY} MPI::MPI_C)

# The only code that includes libtorch (slow to compile): the trainer.
add_library(isph_learn STATIC
  src/learn/message_passing.cpp
  src/learn/gnn_network.cpp
  src/learn/training_data.cpp
  src/learn/train_command.cpp
)
target_compile_options(isph_learn PRIVATE -Wall -Wextra)
target_link_libraries(isph_learn PUBLIC isph_core ${TORCH_LIBRARIES})

# isph does not link libtorch: `isph train` runs isph-train, built beside it (src/app/trainer_exec.hpp).
add_executable(isph src/app/main.cpp src/app/trainer_exec.cpp)
target_link_libraries(isph PRIVATE isph_core)
add_executable(isph-train src/app/train_main.cpp)
target_link_libraries(isph-train PRIVATE isph_learn)
set_target_properties(isph isph-train PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(isph isph-train)

option(ISPH_BUILD_TESTS "Build the tests" ON)
if(ISPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(ISPH_BUILD_BENCH "Build the benchmarks" ON)
if(ISPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
