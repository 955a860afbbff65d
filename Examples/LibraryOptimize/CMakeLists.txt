# A downstream C++ program that runs ParticleSSM's optimizer as a library: domains from in-memory
# distance grids (no files read), the public Schedule, particles written with the IO component.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ParticleSSM install prefix> && cmake --build build
#   ./build/library-optimize <work-folder>
# It also writes the same grids as NRRD files and the same settings as a parameter file, so that
# `pssm-optimize <work-folder>/cli/params.xml` can be compared with it byte for byte (the
# installed-package test does).
cmake_minimum_required(VERSION 3.22)
project(ParticleSSMLibraryOptimize LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ParticleSSM 0.1 REQUIRED COMPONENTS Optimize)

add_executable(library-optimize main.cxx)
target_link_libraries(library-optimize PRIVATE ParticleSSM::Optimize)
