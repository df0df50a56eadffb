# libFuzzer targets over every loader's in-memory path (clang only: -fsanitize=fuzzer), each with AddressSanitizer
# and UndefinedBehaviorSanitizer. Configured by the `fuzz` preset (CMAKE_CXX_COMPILER=clang++,
# ZAHIR_BUILD_FUZZERS=ON); CI runs each target a fixed number of executions from its seeds (label fuzz) and
# every hostile file of tests/data once (label fuzz-regression).
#   Longer campaigns: build/fuzz/tests/fuzz/fuzz_ply -max_total_time=600 CORPUS_DIR tests/fuzz/seeds/ply
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ZAHIR_BUILD_FUZZERS needs clang (libFuzzer): configure with the fuzz preset, "
                        "or -DCMAKE_CXX_COMPILER=clang++ (Debian packages clang and libclang-rt-14-dev)")
endif()

set(ZAHIR_FUZZ_RUNS 20000 CACHE STRING "Executions of each fuzz target in its smoke test")
set(zahir_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(zahir_fuzz_data ${PROJECT_SOURCE_DIR}/tests/data)

# target -> the files of tests/data it also starts from, and the extensions of its hostile regression files
set(zahir_fuzz_off_seed_files tetrahedron.off)
set(zahir_fuzz_off_ext off)
set(zahir_fuzz_ply_ext ply)
set(zahir_fuzz_stl_ext stl)
set(zahir_fuzz_obj_ext obj)
set(zahir_fuzz_mtl_ext mtl)
set(zahir_fuzz_md2_seed_files md2/tetra.md2)
set(zahir_fuzz_md2_ext md2)
set(zahir_fuzz_image_ext)  # the image target reads a selector byte first: its regression files are its own seeds
set(zahir_fuzz_gltf_seed_files gltf/SimpleSkin.gltf)
set(zahir_fuzz_gltf_ext gltf glb)

set(zahir_fuzz_first "")
foreach(name off ply stl obj mtl md2 image gltf)
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp)
    target_link_libraries(${target} PRIVATE zahir::core zahir::gltf)
    target_compile_options(${target} PRIVATE ${zahir_fuzz_flags})
    target_link_options(${target} PRIVATE ${zahir_fuzz_flags})
    # OpenMesh and Eigen are most of each compile: parse them once for all targets.
    if(zahir_fuzz_first)
        target_precompile_headers(${target} REUSE_FROM ${zahir_fuzz_first})
    else()
        target_precompile_headers(${target} PRIVATE <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh> <glm/glm.hpp>
            <vector> <string> <filesystem>)
        set(zahir_fuzz_first ${target})
    endif()

    set(seeds "")
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
        set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
    endif()
    foreach(f IN LISTS zahir_fuzz_${name}_seed_files)
        list(APPEND seeds ${zahir_fuzz_data}/${f})
    endforeach()
    add_test(NAME fuzz.${name} COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${target}> -DRUNS=${ZAHIR_FUZZ_RUNS}
        "-DSEEDS=${seeds}" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)

    set(regressions "")
    foreach(ext IN LISTS zahir_fuzz_${name}_ext)
        file(GLOB found CONFIGURE_DEPENDS ${zahir_fuzz_data}/bad/*.${ext} ${zahir_fuzz_data}/hostile/*.${ext})
        list(APPEND regressions ${found})
    endforeach()
    if(regressions)
        # Each file once: what the unit tests check for its message, checked here for crashes under the fuzzer's
        # own instrumentation.
        add_test(NAME fuzz.${name}.regressions COMMAND ${target} -timeout=20 -rss_limit_mb=2048 -malloc_limit_mb=1024
            ${regressions})
        set_tests_properties(fuzz.${name}.regressions PROPERTIES LABELS fuzz-regression TIMEOUT 300)
    endif()
endforeach()
