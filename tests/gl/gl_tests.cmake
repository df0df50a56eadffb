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
if(NOT ZAHIR_UNITY_TESTS)
    # One file at a time: parse Zahir's headers once. (Batched, the one batch parses them once anyway, faster
    # than building the precompiled header.)
    target_precompile_headers(zahir_gl_tests PRIVATE <doctest/doctest.h> <zahir/zahir.hpp> <zahir/gl/egl_backend.hpp>
        <zahir/render/pipeline.hpp>)
endif()
set_source_files_properties(gl/main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)
zahir_unity_tests(zahir_gl_tests)
set(zahir_gl_env "")
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    # Mesa's llvmpipe keeps about 112 bytes from shader compilation to process exit. Mesa is built without frame
    # pointers, so LeakSanitizer's fast unwinder cannot name its frames and a suppressions file cannot match
    # them (full unwinding makes these tests take many minutes). Leak detection is off for the GL tests only:
    # address and UB checks stay on, the fixture checks every GL object is released, and the unit tests run
    # the same renderers under LeakSanitizer on the null backend.
    set(zahir_gl_env "ASAN_OPTIONS=detect_leaks=0:strict_string_checks=1")
endif()
doctest_discover_tests(zahir_gl_tests TEST_PREFIX "gl." PROPERTIES LABELS gl SKIP_RETURN_CODE 77
    ENVIRONMENT "${zahir_gl_env}")
