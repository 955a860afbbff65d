# A downstream project that reads and writes images and meshes through an installed ParticleSSM:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ParticleSSM install prefix> && cmake --build build
#   ./build/consumer-image-mesh <work-folder>
# ParticleSSM::ImageIO's header exposes itk::Image, so the package config finds ITK for it and puts
# ITK's headers and ITKCommon on this target's lines; ParticleSSM::MeshIO keeps VTK private.
cmake_minimum_required(VERSION 3.22)
project(ParticleSSMConsumerImageMesh LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ParticleSSM 0.1 REQUIRED COMPONENTS ImageIO MeshIO)

add_executable(consumer-image-mesh main.cxx)
target_link_libraries(consumer-image-mesh PRIVATE ParticleSSM::ImageIO ParticleSSM::MeshIO)
