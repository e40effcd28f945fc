cmake_minimum_required(VERSION 3.18)
project(tumbler VERSION 0.1.0 LANGUAGES C CXX)

# tumbler: coupled CFD-DEM for granular mixtures in rotating drums, on PETSc.
# Module dependency order (checked by tests/app/module_order.cmake):
#   config <- io <- analysis ; io <- dem (checkpoints) ; config <- fluid ; dem + fluid <- coupling ;
#   everything <- app

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# -DTUMBLER_MARCH=native (or any -march value): code for that processor (wider vectors, FMA);
# empty, the default: the compiler's portable x86-64. Results differ from the portable build in
# the last bits (fused multiply-adds), so compare runs of one build; every test passes with either
# (bench/dem_drum/results.md gives both speeds).
set(TUMBLER_MARCH "" CACHE STRING "-march value for every target (empty: the portable default)")
if(TUMBLER_MARCH)
  add_compile_options(-march=${TUMBLER_MARCH})
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)

add_library(tumbler_deps INTERFACE)
target_link_libraries(tumbler_deps INTERFACE PkgConfig::PETSC MPI::MPI_CXX Eigen3::Eigen PkgConfig::HDF5)
target_include_directories(tumbler_deps INTERFACE ${CMAKE_SOURCE_DIR}/include)
target_compile_options(tumbler_deps INTERFACE -Wall -Wextra -Wno-unused-parameter)

# -DTUMBLER_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on everything built here (a
# separate build tree; tests/sanitize/run.sh builds one and runs the unit and mpi tests under it).
# Any UB report stops the program (no recovery), so a test cannot pass past one.
option(TUMBLER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TUMBLER_SANITIZE)
  set(tumbler_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(tumbler_deps INTERFACE ${tumbler_san} -g)
  target_link_options(tumbler_deps INTERFACE ${tumbler_san})
endif()

# One object library per module so that each can be built and tested on its own;
# libtumbler is their union.
function(tumbler_module name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(tumbler_${name} OBJECT ${srcs})
  else()
    add_library(tumbler_${name} INTERFACE)
  endif()
  cmake_parse_arguments(M "" "" "DEPENDS" ${ARGN})
  if(srcs)
    target_link_libraries(tumbler_${name} PUBLIC tumbler_deps)
    foreach(d ${M_DEPENDS})
      target_link_libraries(tumbler_${name} PUBLIC tumbler_${d})
    endforeach()
  else()
    target_link_libraries(tumbler_${name} INTERFACE tumbler_deps)
  endif()
  set_property(GLOBAL APPEND PROPERTY TUMBLER_MODULES tumbler_${name})
endfunction()

tumbler_module(config)
tumbler_module(io DEPENDS config)
tumbler_module(analysis DEPENDS config io)
tumbler_module(dem DEPENDS config io)
# The block contact kernel is written for the vectoriser: its loop is marked `omp simd` (no
# OpenMP runtime, only the directive), its square roots need not set errno, and its selects may
# evaluate both sides (-fno-trapping-math: the untaken side is computed on safe operands, so no
# lane divides by zero or roots a negative). The values are IEEE's either way, the same bits;
# without these flags GCC 12 keeps the loop scalar.
set(tumbler_block_flags -fopenmp-simd -fno-math-errno -fno-trapping-math)
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/dem/contact_block.cpp PROPERTIES COMPILE_OPTIONS "${tumbler_block_flags}")
# In a portable x86-64 build the kernel is also compiled for x86-64-v3 (AVX2) and x86-64-v4
# (AVX-512) and the widest the processor has is run (contact_block.cpp; -dem_simd chooses
# another). No fused multiply-adds in them (-ffp-contract=off): every variant gives the baseline's
# bits, so a run's results do not depend on the processor (test_contact_block compares them).
set(TUMBLER_BLOCK_DISPATCH OFF)
if(NOT TUMBLER_MARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(TUMBLER_BLOCK_DISPATCH ON)
  foreach(level 3 4)
    set_source_files_properties(${CMAKE_SOURCE_DIR}/src/dem/contact_block_x86_64_v${level}.cpp PROPERTIES
                                COMPILE_OPTIONS "${tumbler_block_flags};-march=x86-64-v${level};-ffp-contract=off")
  endforeach()
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/dem/contact_block.cpp ${CMAKE_SOURCE_DIR}/src/dem/contact_block_x86_64_v3.cpp
                              ${CMAKE_SOURCE_DIR}/src/dem/contact_block_x86_64_v4.cpp PROPERTIES COMPILE_DEFINITIONS TUMBLER_BLOCK_DISPATCH)
endif()
tumbler_module(fluid DEPENDS config)
tumbler_module(coupling DEPENDS config dem fluid)
tumbler_module(app DEPENDS config analysis io dem fluid coupling)

add_library(libtumbler SHARED)
set_target_properties(libtumbler PROPERTIES OUTPUT_NAME tumbler)
get_property(mods GLOBAL PROPERTY TUMBLER_MODULES)
foreach(m ${mods})
  get_target_property(t ${m} TYPE)
  if(t STREQUAL "OBJECT_LIBRARY")
    target_sources(libtumbler PRIVATE $<TARGET_OBJECTS:${m}>)
  endif()
endforeach()
target_link_libraries(libtumbler PUBLIC tumbler_deps)

file(GLOB app_mains CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/apps/*.cpp)
foreach(main ${app_mains})
  get_filename_component(exe ${main} NAME_WE)
  string(REPLACE "_" "-" exe ${exe})
  add_executable(${exe} ${main})
  target_link_libraries(${exe} PRIVATE libtumbler)
endforeach()

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
