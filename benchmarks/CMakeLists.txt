find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
    message(STATUS "zahir: Google Benchmark not found (apt-get install libbenchmark-dev): benchmarks not built")
    return()
endif()
find_package(Threads REQUIRED)

get_filename_component(ZAHIR_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)

function(zahir_benchmark name)
    add_executable(bench_${name} ${name}.cpp)
    target_link_libraries(bench_${name} PRIVATE zahir::zahir benchmark::benchmark Threads::Threads zahir_warnings)
    target_compile_definitions(bench_${name} PRIVATE
        ZAHIR_SHARED_DATA_DIR="${ZAHIR_SHARED_DATA_DIR}" ZAHIR_BUNDLED_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
    set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()

zahir_benchmark(bandwidth)
zahir_benchmark(load)
zahir_benchmark(contours)
zahir_benchmark(curvature)
zahir_benchmark(keyframes)
zahir_benchmark(skinning)
zahir_benchmark(render)
