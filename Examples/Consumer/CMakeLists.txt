# A downstream project: uses an installed ParticleSSM exactly as a user's own tool would.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ParticleSSM install prefix> && cmake --build build
#   ./build/consumer <work-folder>
cmake_minimum_required(VERSION 3.22)
project(ParticleSSMConsumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ParticleSSM 0.1 REQUIRED COMPONENTS IO)

add_executable(consumer main.cxx)
target_link_libraries(consumer PRIVATE ParticleSSM::IO)
