cmake_minimum_required(VERSION 3.18)
project(sspq_helper LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# `make asan` (tools/asan.sh): the helper and its tests with AddressSanitizer and UBSan, in a
# build directory of their own, the module put outside the package (SSPQ_MODULE_DIR).
option(SSPQ_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(SSPQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
set(SSPQ_MODULE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../sspq_workbench CACHE PATH
    "folder the Python module _sspq is written to")

# Two ways in: `pip install .` / `pip wheel .` (scikit-build-core, pyproject.toml) builds the
# module for the interpreter that runs pip and installs it into the wheel; the Makefile's
# developer build passes FreeCAD's interpreter (/usr/bin/python3) and SSPQ_BUILD_TESTS=ON,
# and the module lands next to the Python package in the checkout.
option(SSPQ_BUILD_TESTS "Build the C++ unit tests (needs GTest)" OFF)

# Every library is looked for before any is required (below, after CGAL), so that one run
# names all that are missing: sspq_workbench.helper_build reads the "SSPQ is missing" line
# and names the system packages to install.
find_package(Python 3 COMPONENTS Interpreter Development.Module)
# 2.12 is the first pybind11 that supports NumPy 2 (older ones read NumPy 1's struct layout
# and crash under NumPy 2). Debian 12 ships 2.10: pip brings a newer one from PyPI.
find_package(pybind11 2.12 CONFIG)
find_package(Eigen3 3.3 NO_MODULE)
find_package(OpenMesh)
find_package(OpenMP COMPONENTS CXX)  # per-face loops over 2 cores

# The pipeline stages, one file each, as a static library shared by the module and the tests.
# The folders mirror the Python stages (sspq_workbench/<stage>/); core/ holds what every stage
# uses (errors, progress, the sparse Cholesky solver).
set(SSPQ_STAGE_DIRS core mesh curvature field remesh fabrication)
add_library(sspq_core STATIC
  # core: progress reporting, the sparse Cholesky factorisation (CHOLMOD)
  src/core/progress_callback.cpp
  src/core/sparse_cholesky.cpp
  # mesh: validation, topology, polygon meshes, I/O, per-face geometry
  src/mesh/edge_topology.cpp
  src/mesh/validate_mesh.cpp
  src/mesh/polygon_mesh.cpp
  src/mesh/mesh_io.cpp
  src/mesh/mesh_io_fields.cpp
  src/mesh/mesh_io_text.cpp
  src/mesh/mesh_io_ply.cpp
  src/mesh/mesh_io_stl.cpp
  src/mesh/mesh_io_openmesh.cpp
  src/mesh/face_geometry.cpp
  src/mesh/vertex_faces.cpp
  src/mesh/vertex_index.cpp
  src/mesh/polygon_vertex_rings.cpp
  # curvature: per-face principal curvatures
  src/curvature/curvature_normal_fit.cpp
  src/curvature/curvature_rusinkiewicz.cpp
  # field: the smoothed cross field, free/fixed faces, conjugate directions
  src/field/face_transport.cpp
  src/field/principal_alignment_weight.cpp
  src/field/hermitian_multigrid.cpp
  src/field/cross_field_smooth.cpp
  src/field/cross_field_energy.cpp
  src/field/comb_cross_field.cpp
  src/field/cross_field_matching.cpp
  src/field/cross_field_singularities.cpp
  src/field/cancel_singularity_pairs.cpp
  src/field/principal_cross_field.cpp
  src/field/free_faces.cpp
  src/field/conjugate_directions.cpp
  # remesh: input remeshing, quad extraction
  src/remesh/isotropic_remesh.cpp
  src/remesh/quad_extraction.cpp
  # fabrication: planarisation against the reference surface, panel measures
  src/fabrication/polygon_planes.cpp
  src/fabrication/quad_mesh_measures.cpp
  src/fabrication/polyline_fairness.cpp
  src/fabrication/reference_surface.cpp
  src/fabrication/planarize_quad_mesh.cpp
)
# Each stage folder is an include directory: sources include headers by name ("mesh_io.h").
list(TRANSFORM SSPQ_STAGE_DIRS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/ OUTPUT_VARIABLE SSPQ_INCLUDE_DIRS)
target_include_directories(sspq_core PUBLIC ${SSPQ_INCLUDE_DIRS})
target_link_libraries(sspq_core PUBLIC Eigen3::Eigen OpenMeshCore OpenMP::OpenMP_CXX)
set_target_properties(sspq_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# CHOLMOD (SuiteSparse): the cross field's coarsest level, the planariser, the parameterisation.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
target_include_directories(sspq_core PUBLIC ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(sspq_core PUBLIC ${CHOLMOD_LIBRARY})
# CGAL (AABB trees: closest points on the reference surface for the planariser).
find_package(CGAL)
set(missing)
foreach(found IN ITEMS Python_Development.Module_FOUND pybind11_FOUND Eigen3_FOUND
                       OpenMesh_FOUND OpenMP_CXX_FOUND CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY
                       CGAL_FOUND)
  if(NOT ${found})
    string(REGEX REPLACE "_(FOUND|INCLUDE_DIR|LIBRARY)$" "" name ${found})
    list(APPEND missing ${name})
  endif()
endforeach()
if(missing)
  list(REMOVE_DUPLICATES missing)
  list(JOIN missing " " missing)
  message(FATAL_ERROR "SSPQ is missing: ${missing}")
endif()
target_link_libraries(sspq_core PUBLIC CGAL::CGAL)
target_compile_options(sspq_core PRIVATE -Wall -Wextra)
# GCC 12 at -O3 reports a false 'may be used uninitialized' inside OpenMesh's property vectors.
set_source_files_properties(src/mesh/mesh_io_openmesh.cpp PROPERTIES COMPILE_OPTIONS
                            -Wno-maybe-uninitialized)

pybind11_add_module(_sspq src/bindings.cpp)
target_link_libraries(_sspq PRIVATE sspq_core)
if(SKBUILD)
  install(TARGETS _sspq LIBRARY DESTINATION sspq_workbench)
else()
  set_target_properties(_sspq PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SSPQ_MODULE_DIR})
endif()

if(NOT SSPQ_BUILD_TESTS)
  return()
endif()
enable_testing()
find_package(GTest REQUIRED)
add_executable(sspq_cpp_tests
  tests/test_validate_mesh.cpp
  tests/test_mesh_io.cpp
  tests/test_curvature.cpp
  tests/test_cross_field.cpp
  tests/test_planarize.cpp
  tests/test_sparse_cholesky.cpp
  tests/test_conjugate_directions.cpp
  tests/test_quad_extraction.cpp
  tests/test_progress_callback.cpp
  tests/test_parallel_exceptions.cpp
)
target_link_libraries(sspq_cpp_tests PRIVATE sspq_core GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(sspq_cpp_tests)
