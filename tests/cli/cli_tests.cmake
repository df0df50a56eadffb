# The command-line tool, run as a user runs it, on real and broken files.

function(zahir_cli_test name)
    cmake_parse_arguments(T "" "CODE;STDERR;STDOUT;OUTPUT;EXPECT_OUTPUT" "ARGS;JSON" ${ARGN})
    # Lists travel to the script joined by '|' (no path or argument here contains one).
    string(REPLACE ";" "|" args "${T_ARGS}")
    string(REPLACE ";" "|" json "${T_JSON}")
    set(defs -DZAHIR=$<TARGET_FILE:zahir_cli> "-DARGS=${args}" -DEXPECT_CODE=${T_CODE})
    if(DEFINED T_STDERR)
        list(APPEND defs "-DEXPECT_STDERR=${T_STDERR}")
    endif()
    if(DEFINED T_STDOUT)
        list(APPEND defs "-DEXPECT_STDOUT=${T_STDOUT}")
    endif()
    if(DEFINED T_OUTPUT)
        list(APPEND defs "-DOUTPUT=${T_OUTPUT}")
    endif()
    if(DEFINED T_EXPECT_OUTPUT)
        list(APPEND defs "-DEXPECT_OUTPUT=${T_EXPECT_OUTPUT}")
    endif()
    if(DEFINED T_JSON)
        list(APPEND defs "-DEXPECT_JSON=${json}")
    endif()
    add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli.cmake)
    set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()

zahir_cli_test(help ARGS --help CODE 0 STDOUT "commands:.*info")
zahir_cli_test(info_help ARGS info --help CODE 0 STDOUT "--weld")
zahir_cli_test(help_info ARGS help info CODE 0 STDOUT "bounding_sphere")
zahir_cli_test(no_args CODE 2 STDERR "missing command")
zahir_cli_test(unknown_command ARGS frobnicate CODE 2 STDERR "unknown command 'frobnicate'")
zahir_cli_test(unknown_option ARGS info --frob x.obj CODE 2 STDERR "unknown option '--frob'")
zahir_cli_test(missing_file ARGS info /nonexistent/cow.obj CODE 2 STDERR "/nonexistent/cow.obj: no such file")
zahir_cli_test(bad_file ARGS info ${ZAHIR_TEST_DATA_DIR}/bad/index_out_of_range.off CODE 2
    STDERR "index_out_of_range.off:7: vertex index 9 out of range")
zahir_cli_test(truncated_file ARGS info ${ZAHIR_TEST_DATA_DIR}/bad/truncated.ply CODE 2
    STDERR "truncated.ply: .*truncated")
zahir_cli_test(info_spot ARGS info ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj CODE 0
    JSON "vertices=2930;faces=5856;boundary_edges=0;components=1;has_uvs=ON;materials.0=default")
zahir_cli_test(info_tetra ARGS info ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off CODE 0
    JSON "vertices=4;faces=4;boundary_edges=0;components=1")

# zahir lines: JSON and SVG on the bundled model, refusals that protect the user's files.
set(lines_out ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
file(MAKE_DIRECTORY ${lines_out})
set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)
zahir_cli_test(lines_help ARGS lines --help CODE 0 STDOUT "silhouette")
zahir_cli_test(lines_json ARGS lines ${spot} -o ${lines_out}/spot.json --lines silhouette,crease CODE 0
    OUTPUT ${lines_out}/spot.json EXPECT_OUTPUT "\"type\": \"crease\""
    JSON "lines.0.type=silhouette|lines.0.closed=ON")
zahir_cli_test(lines_svg ARGS lines ${spot} -o ${lines_out}/spot.svg --hidden dashed CODE 0
    OUTPUT ${lines_out}/spot.svg EXPECT_OUTPUT "<svg .*<g id=\"silhouette\".*<path d=\"M[0-9]")
zahir_cli_test(lines_tetra_no_silhouette_inside ARGS lines ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off
    -o ${lines_out}/tetra.json --lines boundary CODE 0 OUTPUT ${lines_out}/tetra.json EXPECT_OUTPUT "\"lines\": \\[\\]")
zahir_cli_test(lines_bad_extension ARGS lines ${spot} -o ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off CODE 2 STDERR "write .json or .svg")
zahir_cli_test(lines_refuses_existing ARGS lines ${spot} -o ${ZAHIR_TEST_DATA_DIR}/../cli/existing.json CODE 2
    STDERR "exists; pass --force")
zahir_cli_test(lines_unknown_family ARGS lines ${spot} -o ${lines_out}/x.json --lines ridgez CODE 2
    STDERR "unknown line family 'ridgez'")
zahir_cli_test(lines_bad_size ARGS lines ${spot} -o ${lines_out}/x.svg --size 10by10 CODE 2 STDERR "--size expects")

# Every model in ../shared/data/static, with the counts its README gives.
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/static)
    set(d ${ZAHIR_SHARED_DATA_DIR}/static)
    zahir_cli_test(shared_spot ARGS info ${d}/spot/spot_triangulated.obj CODE 0 JSON "vertices=2930;faces=5856")
    zahir_cli_test(shared_spot_quads ARGS info ${d}/spot/spot_quadrangulated.obj CODE 0 JSON "faces=5856")
    zahir_cli_test(shared_bob ARGS info ${d}/bob/bob_tri.obj CODE 0 JSON "vertices=5344;faces=10688;has_uvs=ON")
    zahir_cli_test(shared_bun_zipper ARGS info ${d}/bunny/bun_zipper.ply CODE 0
        JSON "vertices=35947;faces=69451;boundary_edges=223")
    zahir_cli_test(shared_bunny_pmp ARGS info ${d}/bunny/bunny_pmp.off CODE 0
        JSON "vertices=34835;faces=69666;boundary_edges=0")
    zahir_cli_test(shared_bunny_libigl ARGS info ${d}/bunny/bunny_libigl.off CODE 0 JSON "vertices=3485;faces=6966")
    zahir_cli_test(shared_armadillo ARGS info ${d}/armadillo/armadillo_libigl.obj CODE 0
        JSON "vertices=43243;faces=86482")
    zahir_cli_test(shared_fandisk ARGS info ${d}/fandisk/fandisk_pmp.off CODE 0 JSON "vertices=6475;faces=12946")
    zahir_cli_test(shared_teapot ARGS info ${d}/teapot/teapot.obj CODE 0
        JSON "vertices=3644;faces=6320;boundary_edges=1036;dirty.duplicate_vertices=403")
    zahir_cli_test(shared_teapot_weld ARGS info --weld ${d}/teapot/teapot.obj CODE 0
        JSON "vertices=3241;dirty.welded_vertices=403")
    zahir_cli_test(shared_sphere ARGS info ${d}/sphere/sphere_pmp.off CODE 0 JSON "vertices=16070;faces=32136")
    zahir_cli_test(shared_hemisphere ARGS info ${d}/sphere/hemisphere_pmp.off CODE 0
        JSON "vertices=1861;faces=3600;boundary_edges=120")
    zahir_cli_test(shared_sphere_low ARGS info ${d}/sphere/sphere_low_pmp.off CODE 0 JSON "vertices=589;faces=1174")
    zahir_cli_test(shared_camelhead ARGS info ${d}/camelhead/camelhead_libigl.off CODE 0
        JSON "vertices=11381;faces=22704")
endif()

# zahir curvature.
set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)
add_test(NAME cli.curvature_files COMMAND ${CMAKE_COMMAND} -DZAHIR=$<TARGET_FILE:zahir_cli> -DINPUT=${spot}
    -DVERTICES=2930 -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_curvature -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_curvature.cmake)
set_tests_properties(cli.curvature_files PROPERTIES LABELS cli)
zahir_cli_test(curvature_help ARGS curvature --help CODE 0 STDOUT "vertex,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,c0,c1,c2,c3")
zahir_cli_test(curvature_no_output ARGS curvature ${spot} CODE 2 STDERR "missing -o")
zahir_cli_test(curvature_bad_format ARGS curvature ${spot} -o x.txt CODE 2 STDERR "x.txt: unknown output format")
zahir_cli_test(curvature_onto_input ARGS curvature ${spot} -o ${spot} --force CODE 2 STDERR "is an input of this command")
zahir_cli_test(curvature_bad_smooth ARGS curvature ${spot} -o x.csv --smooth abc CODE 2 STDERR "--smooth expects a number")
zahir_cli_test(curvature_both_smooth ARGS curvature ${spot} -o x.csv --smooth 1 --smooth-edges 1 CODE 2
    STDERR "not both")
zahir_cli_test(curvature_missing_file ARGS curvature /nonexistent/cow.obj -o x.csv CODE 2
    STDERR "/nonexistent/cow.obj: no such file")
