# zahir lapped, run as a user runs it: refusals (no context needed), then drawing (label gl, skipped without one).

set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)
set(lapped_out ${CMAKE_CURRENT_BINARY_DIR}/cli-lapped)
file(MAKE_DIRECTORY ${lapped_out})
zahir_cli_test(lapped_help ARGS lapped --help CODE 0 STDOUT "--texture PNG.*--field.*--uv-out")
zahir_cli_test(lapped_listed ARGS --help CODE 0 STDOUT "lapped .*lapped-texture patches")
zahir_cli_test(lapped_no_output ARGS lapped ${spot} CODE 2 STDERR "lapped: missing -o OUT.png")
zahir_cli_test(lapped_missing_texture ARGS lapped ${spot} -o ${lapped_out}/x.png --texture /nonexistent/leaf.png
    CODE 2 STDERR "/nonexistent/leaf.png: no such file")
zahir_cli_test(lapped_malformed_texture ARGS lapped ${spot} -o ${lapped_out}/x.png
    --texture ${ZAHIR_TEST_DATA_DIR}/bad/truncated.png CODE 2 STDERR "truncated.png: not a readable image")
zahir_cli_test(lapped_texture_is_mesh ARGS lapped ${spot} -o ${lapped_out}/x.png --texture ${spot}
    CODE 2 STDERR "spot_triangulated.obj: not a readable image")
zahir_cli_test(lapped_bad_field ARGS lapped ${spot} -o ${lapped_out}/x.png --field swirl CODE 2
    STDERR "unknown --field 'swirl'")
zahir_cli_test(lapped_bad_axis ARGS lapped ${spot} -o ${lapped_out}/x.png --field axis:0,0,0 CODE 2
    STDERR "must not be zero")
zahir_cli_test(lapped_bad_scale ARGS lapped ${spot} -o ${lapped_out}/x.png --scale -1 CODE 2
    STDERR "--scale must be positive")
zahir_cli_test(lapped_bad_stretch ARGS lapped ${spot} -o ${lapped_out}/x.png --max-stretch 1 CODE 2
    STDERR "--max-stretch must be above 1")
zahir_cli_test(lapped_uv_out_ply ARGS lapped ${spot} -o ${lapped_out}/x.png --uv-out ${lapped_out}/x.ply CODE 2
    STDERR "--uv-out writes OBJ")
zahir_cli_test(lapped_missing_file ARGS lapped /nonexistent/cow.obj -o ${lapped_out}/x.png CODE 2
    STDERR "/nonexistent/cow.obj: no such file")

zahir_cli_gl_test(lapped_spot ARGS lapped ${spot} -o ${lapped_out}/spot-lapped.png --size 96x96 --azimuth -150
    --uv-out ${lapped_out}/spot-lapped.obj --seed 3 --force CODE 0 OUTPUT ${lapped_out}/spot-lapped.obj
    EXPECT_OUTPUT "vt -?[0-9][-0-9.e]* -?[0-9][-0-9.e]*.*f [0-9]+/[0-9]+/[0-9]+")
zahir_cli_gl_test(lapped_spot_axis ARGS lapped ${spot} -o ${lapped_out}/spot-axis.png --size 64x64
    --field axis:0,1,0 --scale 0.4 --force CODE 0 JSON "faces=5856;forced_seeds=0;degenerate_faces=0")
zahir_cli_test(lapped_refuses_overwrite ARGS lapped ${spot} -o ${spot} CODE 2 STDERR "is an input")
zahir_cli_gl_test(lapped_gltf ARGS lapped ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --time 1
    -o ${lapped_out}/simpleskin-lapped.png --size 48x48 --force CODE 0 OUTPUT ${lapped_out}/simpleskin-lapped.png)

# Moving surfaces: patches made on the rest pose (time 0) and carried by the motion. The uv OBJs at two times
# must hold the same texture coordinates (the patches stick to the skin) and different positions (it moved).
zahir_cli_gl_test(lapped_md2_t0 ARGS lapped ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --time 0
    -o ${lapped_out}/tetra-t0.png --uv-out ${lapped_out}/tetra-t0.obj --size 32x32 --force CODE 0
    JSON "patches_from_time=0")
zahir_cli_gl_test(lapped_md2_t1 ARGS lapped ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --time 0.06
    -o ${lapped_out}/tetra-t1.png --uv-out ${lapped_out}/tetra-t1.obj --size 32x32 --force CODE 0
    JSON "patches_from_time=0")
set_tests_properties(cli.lapped_md2_t0 cli.lapped_md2_t1 PROPERTIES FIXTURES_SETUP lapped_md2_objs)
add_test(NAME cli.lapped_md2_sticks COMMAND ${CMAKE_COMMAND} -DA=${lapped_out}/tetra-t0.obj
    -DB=${lapped_out}/tetra-t1.obj -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/lapped_same_uvs.cmake)
set_tests_properties(cli.lapped_md2_sticks PROPERTIES FIXTURES_REQUIRED lapped_md2_objs LABELS "cli;gl")
