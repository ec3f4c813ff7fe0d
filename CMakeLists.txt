cmake_minimum_required(VERSION 3.16)
project(epb_dem LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "epb-dem: in-source builds are refused; use a build folder, e.g. cmake -S . -B build")
endif()

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(LIGGGHTS_INCLUDE_DIR /usr/include/liggghts CACHE PATH "LIGGGHTS headers (libliggghts-dev)")
find_library(LIGGGHTS_LIBRARY NAMES liggghts HINTS /usr/lib/x86_64-linux-gnu REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
option(EPB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT EXISTS ${LIGGGHTS_INCLUDE_DIR}/lammps.h)
  message(FATAL_ERROR "epb-dem: LIGGGHTS_INCLUDE_DIR=${LIGGGHTS_INCLUDE_DIR} has no lammps.h (apt-get install libliggghts-dev)")
endif()

# Debian omits the generated style_*.h headers; rebuild them from the
# installed headers, as LIGGGHTS's Make.sh does in a source tree.
set(EPB_GEN_DIR ${CMAKE_BINARY_DIR}/liggghts_generated)
execute_process(
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/cmake/gen_style_headers.py ${LIGGGHTS_INCLUDE_DIR} ${EPB_GEN_DIR}
  RESULT_VARIABLE gen_rc)
if(NOT gen_rc EQUAL 0)
  message(FATAL_ERROR "epb-dem: generating LIGGGHTS style headers failed")
endif()

file(GLOB EPB_FIX_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fixes/fix_*.cpp ${CMAKE_SOURCE_DIR}/fixes/pair_*.cpp
     ${CMAKE_SOURCE_DIR}/fixes/excavation_*.cpp)
# The disc kernels equal the stock contact model to the last bit only if the
# compiler keeps each product rounded (no fused multiply-add); -fno-math-errno
# changes no result (it only drops the errno branch around each square root).
file(GLOB EPB_PAIR_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fixes/pair_*.cpp ${CMAKE_SOURCE_DIR}/fixes/fix_wall_disc2d.cpp)
set_source_files_properties(${EPB_PAIR_SOURCES} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")

add_executable(liggghts-epb src/main.cpp src/register_fixes.cpp ${EPB_FIX_SOURCES})
target_include_directories(liggghts-epb PRIVATE ${CMAKE_SOURCE_DIR}/fixes ${CMAKE_SOURCE_DIR}/src
                                               ${LIGGGHTS_INCLUDE_DIR} ${EPB_GEN_DIR})
target_link_libraries(liggghts-epb PRIVATE ${LIGGGHTS_LIBRARY} MPI::MPI_CXX)
target_compile_options(liggghts-epb PRIVATE -Wall -Wextra -Wno-unused-parameter)
# error lines name the project's sources relative to the repository root
# (fixes/epb_args.h:26), not by the build machine's absolute path
target_compile_options(liggghts-epb PRIVATE -fmacro-prefix-map=${CMAKE_SOURCE_DIR}/=)
if(EPB_SANITIZE)
  target_compile_options(liggghts-epb PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all
                                              -fno-omit-frame-pointer)
  target_link_options(liggghts-epb PRIVATE -fsanitize=address,undefined)
endif()

# The files doc/in_tree_build.md lists, copied into a LIGGGHTS-style src/
# folder and compiled there against the LIGGGHTS headers alone, no project
# include path, no project driver (tests/test_in_tree.py; test
# fixes_compile_in_tree).
set(EPB_INTREE_COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/test_in_tree.py
    --work ${CMAKE_BINARY_DIR}/intree --cxx ${MPI_CXX_COMPILER} --liggghts-include ${LIGGGHTS_INCLUDE_DIR}
    --generated ${EPB_GEN_DIR})
add_custom_target(epb_intree_check COMMAND ${EPB_INTREE_COMMAND} VERBATIM)

enable_testing()
add_subdirectory(tests)
