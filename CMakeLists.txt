cmake_minimum_required(VERSION 3.20)
project(viscogas VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# --- dependencies (Debian packages; tools/setup.sh installs them) -----------------------------
# MPI before SUNDIALS: its parallel vector needs it (the hydro's domain decomposition).
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(SUNDIALS 6 REQUIRED COMPONENTS arkode cvode nvecserial nvecparallel sunmatrixsparse
             sunmatrixdense sunlinsolklu sunlinsoldense sunlinsolspgmr)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "viscogas needs the serial HDF5 (found a parallel one)")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Catch2 2 REQUIRED)
# CHOLMOD (SuiteSparse, with METIS): the nested-dissection ordering of the IMEX stepper's KLU
# factorisations. SuiteSparse 5 on Debian 12 ships no CMake package, so found by name.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

# Version string: project version plus the git commit, refreshed at every build
# (cmake/git_version.cmake) into build/generated/viscogas_version.h.
set(VISCOGAS_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/viscogas_version.h)
add_custom_target(viscogas_version
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                          -DOUT=${VISCOGAS_VERSION_HEADER} -DVERSION=${PROJECT_VERSION}
                          -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
                  BYPRODUCTS ${VISCOGAS_VERSION_HEADER})

# Designated initializers (the case schema) leave fields at their defaults on purpose.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)

# Run-time checks of the whole build (tools/sanitize.sh): e.g. -DVISCOGAS_SANITIZE=address,undefined.
# Every finding aborts the run, so a test that trips one fails.
set(VISCOGAS_SANITIZE "" CACHE STRING "GCC sanitizers for every target (comma-separated), empty for none")
if(VISCOGAS_SANITIZE)
  # -Wno-maybe-uninitialized: with the sanitizers GCC 12 warns inside libstdc++'s <regex>
  # (std::function in its automaton), a false positive that the plain build does not show.
  # -D_GLIBCXX_ASSERTIONS: libstdc++ checks every operator[] (and front, back, ...) against
  # the size, which AddressSanitizer misses inside a vector's capacity.
  add_compile_options(-fsanitize=${VISCOGAS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -Wno-maybe-uninitialized -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=${VISCOGAS_SANITIZE})
endif()

function(viscogas_library name)
  add_library(viscogas_${name} ${ARGN})
  target_include_directories(viscogas_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
endfunction()

# --- modules: physics <- linear, hydro, md <- io, cases <- app <- cli ------------------------
viscogas_library(physics src/physics/gas.cpp src/physics/collision_model.cpp src/physics/hcs.cpp)

viscogas_library(linear src/linear/modes.cpp src/linear/cvode_solver.cpp src/linear/study.cpp)
target_link_libraries(viscogas_linear PUBLIC viscogas_physics Eigen3::Eigen SUNDIALS::cvode
                      SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

viscogas_library(hydro src/hydro/grid.cpp src/hydro/frame.cpp src/hydro/transport.cpp src/hydro/rhs.cpp
                 src/hydro/time_steppers.cpp src/hydro/arkode_imex.cpp src/hydro/krylov.cpp src/hydro/implicit_jacobian.cpp
                 src/hydro/initial.cpp src/hydro/diagnostics.cpp
                 src/hydro/simulation.cpp src/hydro/viscous_stress.cpp src/hydro/decomposition.cpp
                 src/hydro/effects/registry.cpp src/hydro/effects/advection.cpp src/hydro/effects/pressure.cpp
                 src/hydro/effects/viscosity.cpp src/hydro/effects/viscous_heating.cpp
                 src/hydro/effects/heat_conduction.cpp src/hydro/effects/density_heat_flux.cpp
                 src/hydro/effects/cooling.cpp)
target_link_libraries(viscogas_hydro PUBLIC viscogas_physics SUNDIALS::arkode SUNDIALS::nvecserial
                      SUNDIALS::nvecparallel SUNDIALS::sunlinsolspgmr SUNDIALS::HYPRE MPI::MPI_CXX fmt::fmt
                      SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu ${CHOLMOD_LIBRARY})
target_include_directories(viscogas_hydro SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})

viscogas_library(md src/md/engine.cpp src/md/event_calendar.cpp)
target_link_libraries(viscogas_md PUBLIC viscogas_physics)

viscogas_library(io src/io/output_dir.cpp src/io/hdf5_file.cpp src/io/xdmf.cpp)
target_link_libraries(viscogas_io PUBLIC hdf5::hdf5 PRIVATE fmt::fmt)

viscogas_library(cases src/cases/case.cpp src/cases/schema.cpp src/cases/schema_common.cpp
                 src/cases/schema_linear.cpp src/cases/schema_hydro.cpp src/cases/schema_md.cpp
                 src/cases/schema_memory.cpp src/cases/case_physics.cpp)
target_link_libraries(viscogas_cases PUBLIC viscogas_physics viscogas_hydro viscogas_md tomlplusplus::tomlplusplus fmt::fmt)
target_compile_definitions(viscogas_cases PRIVATE VISCOGAS_SOURCE_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")

viscogas_library(app src/app/run.cpp src/app/mpi_session.cpp src/app/run_linear.cpp src/app/run_hydro.cpp src/app/run_md.cpp src/app/interrupt.cpp src/app/progress.cpp
                 src/app/bench_hydro.cpp src/app/bench_work_precision.cpp src/app/bench_md.cpp)
target_link_libraries(viscogas_app PUBLIC viscogas_cases viscogas_linear viscogas_hydro viscogas_md viscogas_io
                      nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(viscogas_app viscogas_version)
target_include_directories(viscogas_app PRIVATE ${CMAKE_BINARY_DIR}/generated)

add_executable(viscogas src/cli/main.cpp)
target_link_libraries(viscogas PRIVATE viscogas_app CLI11::CLI11)

# A research driver (tools/experiments/md_density_waves.cpp; docs/md.md, "Green-Kubo").
add_executable(md_density_waves tools/experiments/md_density_waves.cpp)
target_link_libraries(md_density_waves PRIVATE viscogas_md)

# --- tests ---------------------------------------------------------------------------------
enable_testing()
add_subdirectory(tests)
