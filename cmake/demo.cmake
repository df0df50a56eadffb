# The README's main job (cmake --build --preset release --target demo): describe the bundled model.
# Later issues add rendering here; every output goes to OUT, a folder the user can open.
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${ZAHIR} info ${MODEL} OUTPUT_FILE ${OUT}/spot-info.json RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "demo: zahir info ${MODEL} failed (exit ${rc})")
endif()
file(READ ${OUT}/spot-info.json json)
message("${json}")
message("demo: wrote ${OUT}/spot-info.json")
