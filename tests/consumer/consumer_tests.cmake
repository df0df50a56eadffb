# Outside projects that use Zahir as a user would: find_package after cmake --install, and add_subdirectory.
# ctest --build-and-test configures, builds and runs each one in its own build folder.

set(consumer_bin ${CMAKE_CURRENT_BINARY_DIR}/consumer)
set(consumer_prefix ${consumer_bin}/prefix)
set(consumer_mesh ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off)

add_test(NAME consumer.install
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${consumer_prefix})
set_tests_properties(consumer.install PROPERTIES FIXTURES_SETUP zahir_installed LABELS consumer)

add_test(NAME consumer.find_package
    COMMAND ${CMAKE_CTEST_COMMAND}
        --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer/find_package ${consumer_bin}/find_package
        --build-generator ${CMAKE_GENERATOR}
        --build-options -DCMAKE_PREFIX_PATH=${consumer_prefix} -DCMAKE_BUILD_TYPE=Release
        --test-command consumer ${consumer_mesh})
set_tests_properties(consumer.find_package PROPERTIES FIXTURES_REQUIRED zahir_installed LABELS consumer
    PASS_REGULAR_EXPRESSION "consumer: 4 vertices, 4 faces")

add_test(NAME consumer.add_subdirectory
    COMMAND ${CMAKE_CTEST_COMMAND}
        --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer/add_subdirectory ${consumer_bin}/add_subdirectory
        --build-generator ${CMAKE_GENERATOR}
        --build-options -DZAHIR_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_BUILD_TYPE=Release
        --test-command consumer ${consumer_mesh})
set_tests_properties(consumer.add_subdirectory PROPERTIES LABELS consumer
    PASS_REGULAR_EXPRESSION "consumer: 4 vertices, 4 faces")
