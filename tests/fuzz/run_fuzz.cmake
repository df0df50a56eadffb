# Runs one fuzz target RUNS executions from a fresh copy of its seeds (so the source tree is never written):
#   cmake -DFUZZER=... -DRUNS=N -DSEEDS="dir;file;..." -DWORK=dir -P run_fuzz.cmake
# A fixed count and seed keep CI's time bounded; a crash, a sanitizer report, an input running past 20 s or
# allocating past 1 GiB fails the test, and libFuzzer writes the input as crash-*/timeout-*/oom-* in WORK/..
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
foreach(s IN LISTS SEEDS)
    if(IS_DIRECTORY ${s})
        file(GLOB files ${s}/*)
        file(COPY ${files} DESTINATION ${WORK})
    else()
        file(COPY ${s} DESTINATION ${WORK})
    endif()
endforeach()
get_filename_component(artifacts ${WORK} DIRECTORY)
execute_process(COMMAND ${FUZZER} -runs=${RUNS} -seed=1 -max_len=16384 -timeout=20 -rss_limit_mb=2048
                        -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix=${artifacts}/ ${WORK}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${FUZZER}: exit ${rc} (the failing input is in ${artifacts})")
endif()
