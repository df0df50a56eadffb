add_executable(zahir_cli zahir/main.cpp)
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
