find_package(doctest REQUIRED)
include(doctest)

set(ZAHIR_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/tests/data)
set(ZAHIR_BUNDLED_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
# Large real meshes stay in ../shared/data; tests that use them skip when it is absent.
get_filename_component(ZAHIR_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)

# The test executables compile their files in batches (CMake's unity build): one compile of Zahir's headers per
# batch instead of per file, which is most of CI's build time. File-scope names of the test files therefore share
# a batch: keep them distinct (CI's warnings-as-errors reports a clash or a shadowing). -DZAHIR_UNITY_TESTS=OFF
# compiles one file at a time, for quick rebuilds while editing one test.
option(ZAHIR_UNITY_TESTS "Compile the unit and GL test files in batches" ON)
function(zahir_unity_tests target)
    if(ZAHIR_UNITY_TESTS)
        set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    endif()
endfunction()

# --- unit tests: no GL context ------------------------------------------------------------------------------
# Every tests/unit/test_*.cpp joins the one executable (one PCH, one link).
file(GLOB zahir_unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
add_executable(zahir_unit unit/main.cpp ${zahir_unit_sources})
target_link_libraries(zahir_unit PRIVATE zahir::zahir doctest::doctest zahir_warnings)
target_compile_definitions(zahir_unit PRIVATE
    ZAHIR_TEST_DATA_DIR="${ZAHIR_TEST_DATA_DIR}"
    ZAHIR_BUNDLED_DATA_DIR="${ZAHIR_BUNDLED_DATA_DIR}"
    ZAHIR_SHARED_DATA_DIR="${ZAHIR_SHARED_DATA_DIR}")
# OpenMesh, Eigen and doctest dominate compile time: parse them once. Zahir's own headers stay out of the
# PCH, so that editing one rebuilds only the tests that include it.
target_precompile_headers(zahir_unit PRIVATE <doctest/doctest.h> <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
    <glm/glm.hpp> <vector> <string> <span> <filesystem> <algorithm>)
# main.cpp defines doctest's implementation macro before including it: it cannot share the header.
set_source_files_properties(unit/main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON SKIP_UNITY_BUILD_INCLUSION ON)
zahir_unity_tests(zahir_unit)
# Test names must not contain ';' or '[': CTest would split them into entries that run nothing, or lose them.
foreach(src IN LISTS zahir_unit_sources)
    file(STRINGS ${src} bad_names REGEX "TEST_CASE\\(\"[^\"]*[];[]")
    if(bad_names)
        message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' or '[' (CTest cannot run it): ${bad_names}")
    endif()
endforeach()
doctest_discover_tests(zahir_unit PROPERTIES LABELS unit)

# --- no header includes a higher layer's (tests/layering/check_layers.cmake lists the layers) --------------
add_test(NAME layering.no_upward_includes
    COMMAND ${CMAKE_COMMAND} -DZAHIR_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.cmake)
set_tests_properties(layering.no_upward_includes PROPERTIES LABELS unit)

# --- GL tests: a real EGL context, label gl ------------------------------------------------------------------
include(gl/gl_tests.cmake)

# --- the command-line tool, run as a user runs it -----------------------------------------------------------
if(ZAHIR_BUILD_EXAMPLES)
    include(cli/cli_tests.cmake)
    include(cli/render_tests.cmake)
    include(cli/lapped_tests.cmake)
    if(ZAHIR_BUILD_LIBRARY_EXAMPLES)
        include(cli/example_tests.cmake)
    endif()
    include(cli/io_edges_tests.cmake)
    include(cli/misuse_tests.cmake)
    include(cli/pipeline_tests.cmake)
endif()

# --- misuse that must not compile ----------------------------------------------------------------------------
include(failtest/failtests.cmake)

# --- outside projects: find_package after install, and add_subdirectory ---------------------------------
include(consumer/consumer_tests.cmake)
