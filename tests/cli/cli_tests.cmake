# The command-line tool, run as a user runs it, on real and broken files.

function(zahir_cli_test name)
    cmake_parse_arguments(T "" "CODE;STDERR;STDOUT" "ARGS;JSON" ${ARGN})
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

# glTF skins (issue 8): info on the bundled SimpleSkin and the shared Fox and CesiumMan; pose writes meshes.
set(zahir_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
file(MAKE_DIRECTORY ${zahir_cli_out})
zahir_cli_test(info_simpleskin ARGS info ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf CODE 0
    JSON "format=gltf;vertices=10;faces=8;joints=2;skinned=ON;animations.0.channels=1;animations.0.duration=5.5")
zahir_cli_test(pose_help ARGS pose --help CODE 0 STDOUT "--skinning lbs.dqs")
zahir_cli_test(pose_simpleskin ARGS pose ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --time 1 --skinning dqs --force
    -o ${zahir_cli_out}/simpleskin_t1.off CODE 0)
zahir_cli_test(pose_bad_animation ARGS pose ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --animation Dance --force
    -o ${zahir_cli_out}/x.ply CODE 2 STDERR "has no animation 'Dance' \\(1 animations")
zahir_cli_test(pose_bad_method ARGS pose ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --skinning xyz
    -o ${zahir_cli_out}/x.ply CODE 2 STDERR "--skinning must be lbs or dqs")
zahir_cli_test(pose_no_output ARGS pose ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf CODE 2 STDERR "missing -o")
zahir_cli_test(info_gltf_missing ARGS info /nonexistent/fox.glb CODE 2 STDERR "/nonexistent/fox.glb: no such file")
# The first 500 bytes of SimpleSkin.gltf (CC0): JSON cut short.
zahir_cli_test(info_gltf_truncated ARGS info ${ZAHIR_TEST_DATA_DIR}/bad/truncated_simpleskin.gltf CODE 2
    STDERR "truncated_simpleskin.gltf: invalid glTF")
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/skinned)
    set(d ${ZAHIR_SHARED_DATA_DIR}/skinned)
    zahir_cli_test(shared_fox ARGS info ${d}/fox/Fox.glb CODE 0
        JSON "format=glb;vertices=1728;faces=576;joints=24;animations.0.name=Survey;animations.1.name=Walk;animations.2.name=Run")
    zahir_cli_test(shared_cesiumman ARGS info ${d}/cesiumman/CesiumMan.glb CODE 0
        JSON "vertices=3273;faces=4672;joints=19;animations.0.index=0")
    zahir_cli_test(pose_fox_walk ARGS pose ${d}/fox/Fox.glb --animation Walk --time 0.4 --skinning dqs --weld --force
        -o ${zahir_cli_out}/fox_walk.ply CODE 0)
    zahir_cli_test(pose_cesiumman_index ARGS pose ${d}/cesiumman/CesiumMan.glb --animation 0 --time 1 --force
        -o ${zahir_cli_out}/cesiumman.obj CODE 0)
endif()
