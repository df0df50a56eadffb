# One translation unit per command (NAME.cpp; NAME.hpp declares its help and entry point), so the commands compile
# in parallel and no unit holds every command's instantiations. main.cpp is the table of commands.
add_executable(zahir_cli zahir/main.cpp zahir/animate.cpp zahir/curvature.cpp zahir/export.cpp zahir/info.cpp
    zahir/lapped.cpp zahir/lines.cpp zahir/manifest.cpp zahir/pose.cpp zahir/render.cpp zahir/run.cpp zahir/tam.cpp)
target_include_directories(zahir_cli PRIVATE zahir)
set_target_properties(zahir_cli PROPERTIES OUTPUT_NAME zahir RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(zahir_cli PRIVATE zahir::zahir zahir_warnings)
target_compile_definitions(zahir_cli PRIVATE ZAHIR_VERSION="${PROJECT_VERSION}")
if(ZAHIR_INSTALL)
    install(TARGETS zahir_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The README's main job: run the tool on the bundled model and leave the result in out/.
set(ZAHIR_DEMO_MODEL ${PROJECT_SOURCE_DIR}/data/spot/spot_triangulated.obj)
set(ZAHIR_DEMO_OUT ${PROJECT_SOURCE_DIR}/out)
add_custom_target(demo
    COMMAND ${CMAKE_COMMAND} -DZAHIR=$<TARGET_FILE:zahir_cli> -DMODEL=${ZAHIR_DEMO_MODEL} -DOUT=${ZAHIR_DEMO_OUT}
            -DTEXTURE=${PROJECT_SOURCE_DIR}/data/spot/spot_texture.png
            -P ${PROJECT_SOURCE_DIR}/cmake/demo.cmake
    DEPENDS zahir_cli
    VERBATIM)

if(NOT ZAHIR_BUILD_LIBRARY_EXAMPLES)
    return()
endif()

# Small programs, one idea each, for people building on the library (README, "Using Zahir in your project"):
# bin/custom_family (a line family of your own, to SVG), bin/animated_lines (lines on an MD2 or skinned glTF,
# frame by frame), bin/custom_pipeline (a shading model, strokes and an image pass of your own, to PNG). The
# tests run each one (tests/cli/example_tests.cmake).
foreach(example custom_family animated_lines custom_pipeline)
    add_executable(example_${example} ${example}/${example}.cpp)
    set_target_properties(example_${example} PROPERTIES OUTPUT_NAME ${example}
        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
target_link_libraries(example_custom_family PRIVATE zahir::core zahir_warnings)
# The same program against the compiled core (zahir::compiled): the tests check it writes the same bytes.
add_executable(example_custom_family_compiled custom_family/custom_family.cpp)
set_target_properties(example_custom_family_compiled PROPERTIES OUTPUT_NAME custom_family_compiled
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(example_custom_family_compiled PRIVATE zahir::compiled zahir_warnings)
target_link_libraries(example_animated_lines PRIVATE zahir::core zahir::gltf zahir_warnings)
target_link_libraries(example_custom_pipeline PRIVATE zahir::zahir zahir_warnings)

# bin/benchmark_family: your line family timed against the built-in one with the library's benchmark helpers
# (zahir/bench/: the memory-floor probe, the 16-view orbit, the shared real meshes). Needs Google Benchmark.
find_package(benchmark QUIET)
if(benchmark_FOUND)
    find_package(Threads REQUIRED)
    add_executable(example_benchmark_family benchmark_family/benchmark_family.cpp)
    set_target_properties(example_benchmark_family PROPERTIES OUTPUT_NAME benchmark_family
        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    target_link_libraries(example_benchmark_family PRIVATE zahir::core benchmark::benchmark Threads::Threads
        zahir_warnings)
endif()
