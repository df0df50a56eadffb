# cmake -DA=first.obj -DB=second.obj -P lapped_same_uvs.cmake: the two OBJs of `zahir lapped --uv-out` at two
# times of one animation hold the same texture coordinates ("vt" lines, the patches carried by the motion) and
# different positions ("v" lines: the surface moved). Fails when either file is missing (its test was skipped or
# failed).
foreach(f A B)
    if(NOT EXISTS "${${f}}")
        message(FATAL_ERROR "${${f}} missing")
    endif()
    file(STRINGS "${${f}}" ${f}_vt REGEX "^vt ")
    file(STRINGS "${${f}}" ${f}_v REGEX "^v ")
endforeach()
list(LENGTH A_vt n)
if(n EQUAL 0)
    message(FATAL_ERROR "${A}: no texture coordinates")
endif()
if(NOT A_vt STREQUAL B_vt)
    message(FATAL_ERROR "the texture coordinates differ between ${A} and ${B}: the patches did not stick")
endif()
if(A_v STREQUAL B_v)
    message(FATAL_ERROR "the positions are the same in ${A} and ${B}: the two times did not move the surface")
endif()
message(STATUS "${n} texture coordinates identical, positions moved")
