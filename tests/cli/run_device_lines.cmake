# zahir lines with --device cpu and --device gpu on one model: the same JSON, byte for byte (the
# GPU frame path's lines are the CPU's: gpu/frame_extractor.hpp), for silhouettes and suggestive lines (without
# visibility: it runs on the CPU after the extraction, the same code for both); then render --lines with
# --device gpu (its extraction makes a context of its own beside render's), which must draw the same picture.
# (SVG and visibility are drawn from these lines by the same code for both devices; each GPU run costs about
# 1.5 s of context and shader compilation in Debug, so the test has two.)
#   -DZAHIR=path -DMODEL=file -DOUT=folder
file(MAKE_DIRECTORY ${OUT})
set(families silhouette,suggestive,suggestive_highlight)
foreach(run "json;none")
    list(GET run 0 ext)
    list(GET run 1 visibility)
    foreach(device cpu gpu)
        set(file_${device} ${OUT}/lines-${visibility}-${device}.${ext})
        execute_process(COMMAND ${ZAHIR} lines ${MODEL} -o ${file_${device}} --lines ${families} --visibility
            ${visibility} --device ${device} --force RESULT_VARIABLE code ERROR_VARIABLE err)
        if(NOT code EQUAL 0)
            message(FATAL_ERROR "lines --device ${device} (${ext}, ${visibility}): exit ${code}: ${err}")
        endif()
    endforeach()
    file(SHA256 ${file_cpu} a)
    file(SHA256 ${file_gpu} b)
    if(NOT a STREQUAL b)
        message(FATAL_ERROR "${file_cpu} and ${file_gpu} differ")
    endif()
    file(READ ${file_cpu} text)
    if(NOT text MATCHES "suggestive")
        message(FATAL_ERROR "${file_cpu}: no suggestive lines (the comparison would prove little)")
    endif()
endforeach()
foreach(device cpu gpu)
    execute_process(COMMAND ${ZAHIR} render ${MODEL} -o ${OUT}/render-${device}.png --lines ${families} --size 96x64 --visibility none
        --device ${device} --force RESULT_VARIABLE code ERROR_VARIABLE err)
    if(NOT code EQUAL 0)
        message(FATAL_ERROR "render --lines --device ${device}: exit ${code}: ${err}")
    endif()
endforeach()
file(SHA256 ${OUT}/render-cpu.png a)
file(SHA256 ${OUT}/render-gpu.png b)
if(NOT a STREQUAL b)
    message(FATAL_ERROR "render --device gpu drew another picture than --device cpu")
endif()
message(STATUS "cpu and gpu outputs identical")
