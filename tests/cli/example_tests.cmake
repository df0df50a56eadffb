# The example programs (examples/*/), run as a user runs them on the bundled model and real animated files.
set(zahir_examples_out ${CMAKE_CURRENT_BINARY_DIR}/examples_out)
file(MAKE_DIRECTORY ${zahir_examples_out})
set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)

add_test(NAME example.custom_family COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:example_custom_family>;${spot};${zahir_examples_out}/custom_family.svg"
    -DOUTPUTS=${zahir_examples_out}/custom_family.svg "-DCONTAINS=<g id=\"angle_contour\" fill=\"none\" stroke=\"#2060c0\"" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_example.cmake)

# The compiled core (zahir::compiled) gives the same program the same output, byte for byte.
add_test(NAME example.custom_family_compiled COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:example_custom_family_compiled>;${spot};${zahir_examples_out}/custom_family_compiled.svg"
    -DOUTPUTS=${zahir_examples_out}/custom_family_compiled.svg
    -DSAME_AS=${zahir_examples_out}/custom_family.svg -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_example.cmake)
set_tests_properties(example.custom_family_compiled PROPERTIES LABELS "cli;example" DEPENDS example.custom_family)

add_test(NAME example.animated_lines_md2 COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:example_animated_lines>;${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2;${zahir_examples_out}/tetra;2;0.2"
    "-DOUTPUTS=${zahir_examples_out}/tetra_000.svg;${zahir_examples_out}/tetra_001.svg" "-DCONTAINS=<path"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_example.cmake)
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/skinned/fox/Fox.glb)
    add_test(NAME example.animated_lines_fox COMMAND ${CMAKE_COMMAND}
        "-DCOMMAND=$<TARGET_FILE:example_animated_lines>;${ZAHIR_SHARED_DATA_DIR}/skinned/fox/Fox.glb;${zahir_examples_out}/fox;3;0.6"
        "-DOUTPUTS=${zahir_examples_out}/fox_000.svg;${zahir_examples_out}/fox_001.svg;${zahir_examples_out}/fox_002.svg"
        "-DCONTAINS=<path" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_example.cmake)
else()
    message(STATUS "example.animated_lines_fox: ../shared/data absent, not run")
endif()

add_test(NAME example.custom_pipeline COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=$<TARGET_FILE:example_custom_pipeline>;${spot};${zahir_examples_out}/custom_pipeline.png"
    -DOUTPUTS=${zahir_examples_out}/custom_pipeline.png -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_example.cmake)

set_tests_properties(example.custom_family example.animated_lines_md2 PROPERTIES LABELS "cli;example")
if(TEST example.animated_lines_fox)
    set_tests_properties(example.animated_lines_fox PROPERTIES LABELS "cli;example")
endif()
# An EGL context: the gl label, and the GL tests' leak setting under ASan (tests/gl/gl_tests.cmake: Mesa keeps
# 112 bytes that LeakSanitizer cannot attribute).
set_tests_properties(example.custom_pipeline PROPERTIES LABELS "gl;example" ENVIRONMENT "${zahir_gl_env}")

# The benchmark example on the bundled model (the shared meshes are too slow to load in Debug and ASan): one
# short run must print both rows and the floor.
if(TARGET example_benchmark_family)
    add_test(NAME example.benchmark_family COMMAND ${CMAKE_COMMAND}
        "-DCOMMAND=$<TARGET_FILE:example_benchmark_family>;--benchmark_min_time=0.01;${spot}"
        "-DSTDOUT_CONTAINS=family/spot_triangulated/builtin;family/spot_triangulated/yours;floor/triad"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_example.cmake)
    set_tests_properties(example.benchmark_family PROPERTIES LABELS "cli;example")
    add_test(NAME example.benchmark_family_bad_mesh COMMAND example_benchmark_family
        ${ZAHIR_TEST_DATA_DIR}/no_such_mesh.obj)
    set_tests_properties(example.benchmark_family_bad_mesh PROPERTIES LABELS "cli;example"
        PASS_REGULAR_EXPRESSION "benchmark_family: [^\n]*no_such_mesh.obj: no such file")
endif()
