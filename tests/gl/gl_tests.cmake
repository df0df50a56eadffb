# GL tests: a real EGL context (Mesa llvmpipe in CI). Every tests/gl/test_*.cpp joins one executable; each test
# case runs as its own CTest test, labelled gl. Without a context the runner exits 77 with the reason, which
# CTest reports as skipped; set ZAHIR_REQUIRE_GL=1 (CI does) to make that a failure.
file(GLOB zahir_gl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/test_*.cpp)
add_executable(zahir_gl_tests gl/main.cpp ${zahir_gl_sources})
target_link_libraries(zahir_gl_tests PRIVATE zahir::zahir doctest::doctest zahir_warnings)
target_compile_definitions(zahir_gl_tests PRIVATE
    ZAHIR_TEST_DATA_DIR="${ZAHIR_TEST_DATA_DIR}"
    ZAHIR_BUNDLED_DATA_DIR="${ZAHIR_BUNDLED_DATA_DIR}"
    ZAHIR_SHARED_DATA_DIR="${ZAHIR_SHARED_DATA_DIR}")
target_precompile_headers(zahir_gl_tests PRIVATE <doctest/doctest.h> <zahir/zahir.hpp> <zahir/gl/egl_backend.hpp>
    <zahir/render/pipeline.hpp>)
set_source_files_properties(gl/main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
set(zahir_gl_env "")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gl/lsan.supp)
    # Mesa's llvmpipe keeps some allocations to process exit; the file names Mesa's libraries only.
    set(zahir_gl_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/gl/lsan.supp:print_suppressions=0")
endif()
doctest_discover_tests(zahir_gl_tests TEST_PREFIX "gl." PROPERTIES LABELS gl SKIP_RETURN_CODE 77
    ENVIRONMENT "${zahir_gl_env}")
