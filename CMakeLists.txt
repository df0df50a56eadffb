cmake_minimum_required(VERSION 3.25)
project(zahir VERSION 0.1.0 DESCRIPTION "Header-only C++20 templates for non-photorealistic rendering" LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ZAHIR_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(ZAHIR_BUILD_TESTS "Build Zahir's tests" ${ZAHIR_IS_TOP_LEVEL})
option(ZAHIR_BUILD_EXAMPLES "Build the zahir command-line tool and examples" ${ZAHIR_IS_TOP_LEVEL})
option(ZAHIR_BUILD_BENCHMARKS "Build Zahir's benchmarks (Google Benchmark)" ${ZAHIR_IS_TOP_LEVEL})
option(ZAHIR_WARNINGS_AS_ERRORS "Treat warnings in Zahir's own code as errors" OFF)
option(ZAHIR_INSTALL "Generate Zahir's install rules" ${ZAHIR_IS_TOP_LEVEL})
option(ZAHIR_BUILD_FUZZERS "Build the libFuzzer targets over the loaders (clang; the fuzz preset)" OFF)

include(ZahirDependencies)

# --- the library: header-only INTERFACE targets ------------------------------------------------------------
# zahir::core   concepts, math, meshes (OpenMesh), surfaces and loaders (image decoding for MD2 skins: libstb)
# zahir::gltf   the glTF 2.0 loader (io/gltf.hpp: tinygltf); zahir/zahir.hpp does not include it
# zahir::image  PNG reading and writing, animated PNG (io/png.hpp, io/apng.hpp: stb_image, stb_image_write from libstb)
# zahir::gl     the GL layer and renderers (gl/, render/): libepoxy, which loads EGL and GL at run time
# zahir::zahir  everything
add_library(zahir_core INTERFACE)
add_library(zahir::core ALIAS zahir_core)
set_target_properties(zahir_core PROPERTIES EXPORT_NAME core)
target_compile_features(zahir_core INTERFACE cxx_std_20)
target_include_directories(zahir_core INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(zahir_core INTERFACE OpenMeshCore Eigen3::Eigen glm::glm PkgConfig::zahir_stb)

add_library(zahir_gltf INTERFACE)
add_library(zahir::gltf ALIAS zahir_gltf)
set_target_properties(zahir_gltf PROPERTIES EXPORT_NAME gltf)
target_link_libraries(zahir_gltf INTERFACE zahir_core TinyGLTF::TinyGLTF)

add_library(zahir_image INTERFACE)
add_library(zahir::image ALIAS zahir_image)
set_target_properties(zahir_image PROPERTIES EXPORT_NAME image)
target_link_libraries(zahir_image INTERFACE zahir_core)

add_library(zahir_gl INTERFACE)
add_library(zahir::gl ALIAS zahir_gl)
set_target_properties(zahir_gl PROPERTIES EXPORT_NAME gl)
target_link_libraries(zahir_gl INTERFACE zahir_core zahir_image PkgConfig::zahir_epoxy)

add_library(zahir INTERFACE)
add_library(zahir::zahir ALIAS zahir)
set_target_properties(zahir PROPERTIES EXPORT_NAME zahir)
target_link_libraries(zahir INTERFACE zahir_core zahir_gltf zahir_image zahir_gl)

# --- our own code's warnings (never forced on consumers) --------------------------------------------------
# The optional compiled core (libigl's static-library mode, include/zahir/core/compiled.hpp): the non-template
# cores compiled once into a static library; a program links zahir::compiled in place of zahir::core and its
# translation units see declarations only (the loaders: about half of a small -O2 program's compile time).
# Built on demand (a target that links it), installed with ZAHIR_COMPILED_CORE=ON.
option(ZAHIR_COMPILED_CORE "Install the compiled core (zahir::compiled) beside the header-only targets" OFF)
set(zahir_compiled_sources include/zahir/compiled/io_load.cpp)
if(ZAHIR_COMPILED_CORE)
    add_library(zahir_compiled_objects STATIC ${zahir_compiled_sources})
else()
    add_library(zahir_compiled_objects STATIC EXCLUDE_FROM_ALL ${zahir_compiled_sources})
endif()
set_target_properties(zahir_compiled_objects PROPERTIES EXPORT_NAME compiled_objects POSITION_INDEPENDENT_CODE ON)
target_link_libraries(zahir_compiled_objects PUBLIC zahir_core)
target_compile_definitions(zahir_compiled_objects PRIVATE ZAHIR_COMPILED_CORE ZAHIR_COMPILED_CORE_IMPL)
add_library(zahir_compiled INTERFACE)
add_library(zahir::compiled ALIAS zahir_compiled)
set_target_properties(zahir_compiled PROPERTIES EXPORT_NAME compiled)
target_compile_definitions(zahir_compiled INTERFACE ZAHIR_COMPILED_CORE)
target_link_libraries(zahir_compiled INTERFACE zahir_core zahir_compiled_objects)

add_library(zahir_warnings INTERFACE)
target_compile_options(zahir_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    $<$<BOOL:${ZAHIR_WARNINGS_AS_ERRORS}>:-Werror>)

if(ZAHIR_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
if(ZAHIR_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(ZAHIR_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()
if(ZAHIR_BUILD_FUZZERS)
    enable_testing()
    add_subdirectory(tests/fuzz)
endif()

# --- install and export ---------------------------------------------------------------------------------------
if(ZAHIR_INSTALL)
    install(DIRECTORY include/zahir DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.cpp" EXCLUDE)
    set(zahir_installed zahir_core zahir_gltf zahir_image zahir_gl zahir)
    if(ZAHIR_COMPILED_CORE)
        list(APPEND zahir_installed zahir_compiled_objects zahir_compiled)
    endif()
    install(TARGETS ${zahir_installed} EXPORT zahirTargets)
    install(EXPORT zahirTargets NAMESPACE zahir:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/zahir)
    configure_package_config_file(cmake/zahirConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/zahirConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/zahir)
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/zahirConfigVersion.cmake
        COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/zahirConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/zahirConfigVersion.cmake
        cmake/ZahirDependencies.cmake DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/zahir)
    install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/zahir)
endif()
