cmake_minimum_required(VERSION 3.25)
project(zahir_consumer_find_package LANGUAGES CXX)
find_package(zahir 0.1 CONFIG REQUIRED)
add_executable(consumer ../consumer.cpp)
# zahir::core alone: OpenMesh, Eigen, GLM and libstb; no tinygltf, no GL
target_link_libraries(consumer PRIVATE zahir::core)
