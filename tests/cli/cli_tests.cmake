# The command-line tool, run as a user runs it, on real and broken files.

function(zahir_cli_test name)
    cmake_parse_arguments(T "" "CODE;STDERR;STDOUT;OUTPUT;EXPECT_OUTPUT;NOT_STDERR;NOT_STDOUT;STDOUT_FILE;FILE_SIZE_LIMIT;KEEP"
        "ARGS;JSON" ${ARGN})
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
    foreach(opt NOT_STDERR NOT_STDOUT STDOUT_FILE FILE_SIZE_LIMIT KEEP)
        if(DEFINED T_${opt})
            list(APPEND defs "-D${opt}=${T_${opt}}")
        endif()
    endforeach()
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
# --orient: the tetrahedron reversed is "inward"; auto (the default) turns it outward and says so, keep does not.
zahir_cli_test(info_orientation_outward ARGS info ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off CODE 0
    JSON "orientation=outward;orientation_components.outward=1;reversed_faces=0")
zahir_cli_test(info_orientation_inward ARGS info ${ZAHIR_TEST_DATA_DIR}/tetrahedron_inward.off CODE 0
    JSON "orientation=inward;orientation_components.inward=1;reversed_faces=4"
    STDOUT "orientation: 4 faces of 1 of 1 components reversed")
zahir_cli_test(info_orientation_keep ARGS info --orient keep ${ZAHIR_TEST_DATA_DIR}/tetrahedron_inward.off CODE 0
    JSON "orientation=inward;reversed_faces=0")
zahir_cli_test(info_orientation_flip ARGS info --orient flip ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off CODE 0
    JSON "orientation=outward;reversed_faces=4")
zahir_cli_test(info_orientation_bad ARGS info --orient sideways ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off CODE 2
    STDERR "--orient must be auto, keep or flip, got 'sideways'")
# --up-axis (issue 17 point 4): the model is turned so that the named axis points up along +Y, before anything
# else; an MD2 is Z-up by format, so it is turned unless --up-axis y keeps the file's coordinates. tetra.md2's
# vertex 0 is (0, 10, 81.5) in the file: Y-up, the top of the box is 81.5 on Y instead of Z.
zahir_cli_test(info_up_axis_default ARGS info ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off CODE 0
    JSON "up_axis=y;axis_conversion=none")
zahir_cli_test(info_up_axis_md2 ARGS info ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 CODE 0
    JSON "up_axis=z;axis_conversion=(x, y, z) -> (x, z, -y);bbox.max.1=81.5")
zahir_cli_test(info_up_axis_md2_file_axes ARGS info --up-axis y ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 CODE 0
    JSON "up_axis=y;axis_conversion=none;bbox.max.2=81.5")
zahir_cli_test(info_up_axis_gltf ARGS info --up-axis=-x ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf CODE 0
    JSON "up_axis=-x;axis_conversion=(x, y, z) -> (y, -x, z)")
zahir_cli_test(up_axis_bad ARGS lines ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off --up-axis w -o x.json CODE 2
    STDERR "lines: --up-axis must be y, z, -z, x, -x or -y, got 'w'")
add_test(NAME cli.up_axis_lines COMMAND ${CMAKE_COMMAND} -DMODE=lines -DZAHIR=$<TARGET_FILE:zahir_cli>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli-up-axis-lines -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_up_axis.cmake)
set_tests_properties(cli.up_axis_lines PROPERTIES LABELS cli)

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
zahir_cli_test(lines_orientation_warning ARGS lines ${ZAHIR_TEST_DATA_DIR}/tetrahedron_inward.off
    -o ${lines_out}/tetra_inward.json CODE 0 OUTPUT ${lines_out}/tetra_inward.json
    STDERR "tetrahedron_inward.off: warning: orientation: 4 faces of 1 of 1 components reversed")
zahir_cli_test(lines_bad_extension ARGS lines ${spot} -o ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off CODE 2 STDERR "write .json or .svg")
zahir_cli_test(lines_refuses_existing ARGS lines ${spot} -o ${ZAHIR_TEST_DATA_DIR}/../cli/existing.json CODE 2
    STDERR "exists; pass --force")
zahir_cli_test(lines_unknown_family ARGS lines ${spot} -o ${lines_out}/x.json --lines ridgez CODE 2
    STDERR "unknown line family 'ridgez'")
zahir_cli_test(lines_sc_test_rtsc ARGS lines ${spot} -o ${lines_out}/spot-rtsc.json --lines suggestive --sc-test rtsc
    --azimuth 200 CODE 0 OUTPUT ${lines_out}/spot-rtsc.json EXPECT_OUTPUT "\"type\": \"suggestive\"")
zahir_cli_test(lines_sc_test_bad ARGS lines ${spot} -o ${lines_out}/x.json --sc-test trimesh CODE 2
    STDERR "--sc-test must be zahir or rtsc, got 'trimesh'")
zahir_cli_test(lines_bad_size ARGS lines ${spot} -o ${lines_out}/x.svg --size 10by10 CODE 2 STDERR "--size expects")
zahir_cli_test(lines_ridges_json ARGS lines ${spot} -o ${lines_out}/spot-ridges.json
    --lines ridge,valley,suggestive_highlight,principal_highlight --ridge-thresh 0.05 CODE 0
    OUTPUT ${lines_out}/spot-ridges.json EXPECT_OUTPUT "\"type\": \"ridge\".*\"type\": \"valley\"")
zahir_cli_test(lines_bad_visibility ARGS lines ${spot} -o ${lines_out}/x.json --visibility zbuffer CODE 2
    STDERR "--visibility must be none, raycast or depth, got 'zbuffer'")
zahir_cli_test(lines_apparent_ridge_json ARGS lines ${spot} -o ${lines_out}/spot-apparent.json
    --lines silhouette,apparent_ridge CODE 0
    OUTPUT ${lines_out}/spot-apparent.json EXPECT_OUTPUT "\"type\": \"silhouette\".*\"type\": \"apparent_ridge\"")
zahir_cli_test(lines_apparent_ridge_svg ARGS lines ${spot} -o ${lines_out}/spot-apparent.svg
    --lines silhouette,apparent_ridge --ar-thresh 0.2 CODE 0 OUTPUT ${lines_out}/spot-apparent.svg EXPECT_OUTPUT "<svg")
# Animated inputs at one instant: tetra.md2's 'wave' lifts the model by 1 between its two keys (10 fps), so half-way
# (t = 0.05 s) the silhouette's bottom corners are at y = 5.5 instead of 5.
set(tetra ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2)
zahir_cli_test(lines_md2_start ARGS lines ${tetra} --animation wave -o ${lines_out}/tetra-0.json --lines silhouette
    --force CODE 0 OUTPUT ${lines_out}/tetra-0.json EXPECT_OUTPUT "\"silhouette\".*, 5, -9\\.[0-9]+\\].*, 5, 0\\]")
zahir_cli_test(lines_md2_halfway ARGS lines ${tetra} --animation wave --time 0.05 -o ${lines_out}/tetra-half.json
    --lines silhouette --force CODE 0 OUTPUT ${lines_out}/tetra-half.json
    EXPECT_OUTPUT "\"silhouette\".*, 5\\.5, -9\\.[0-9]+\\].*, 5\\.5, 0\\]")
zahir_cli_test(lines_gltf_svg ARGS lines ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --time 1.5 --lines boundary
    -o ${lines_out}/simpleskin.svg --force CODE 0 OUTPUT ${lines_out}/simpleskin.svg EXPECT_OUTPUT "<g id=\"boundary\"[^<]*<path d=\"M")
zahir_cli_test(lines_time_on_static ARGS lines ${spot} --time 1 -o ${lines_out}/x.json CODE 2
    STDERR "--animation and --time are for animated inputs")
# --frame N (issue 17): keyframe N exactly, on every command that takes a model (lines here; render, gallery
# and lapped read the instant the same way, through instant_input.hpp).
zahir_cli_test(lines_md2_frame ARGS lines ${tetra} --animation wave --frame 1 -o ${lines_out}/tetra-f1.json
    --lines silhouette --force CODE 0 OUTPUT ${lines_out}/tetra-f1.json
    EXPECT_OUTPUT "\"silhouette\".*, 6, -9\\.[0-9]+\\].*, 6, 0\\]")
zahir_cli_test(lines_frame_beyond ARGS lines ${tetra} --animation wave --frame 2 -o ${lines_out}/x.json CODE 2
    STDERR "lines: --frame 2 is beyond the 2 frames of 'wave'")
zahir_cli_test(lines_frame_and_time ARGS lines ${tetra} --frame 1 --time 0.1 -o ${lines_out}/x.json CODE 2
    STDERR "give --time or --frame, not both")
zahir_cli_test(lines_frame_on_gltf ARGS lines ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --frame 1
    -o ${lines_out}/x.json CODE 2 STDERR "--frame is for keyframe files")
zahir_cli_test(render_frame_on_static ARGS render ${spot} --frame 1 -o ${lines_out}/x.png CODE 2
    STDERR "--frame for the keyframe ones")
zahir_cli_test(lapped_help_frame ARGS lapped --help CODE 0 STDOUT "--frame N")
zahir_cli_test(lines_gltf_no_such_clip ARGS lines ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --animation 3
    -o ${lines_out}/x.json CODE 2 STDERR "has no animation '3'")
zahir_cli_test(lines_md2_no_such_animation ARGS lines ${tetra} --animation jump -o ${lines_out}/x.json CODE 2
    STDERR "lines: [^ ]*tetra.md2: --animation: no animation 'jump'")
zahir_cli_test(lines_time_not_finite ARGS lines ${tetra} --time nan -o ${lines_out}/x.json CODE 2
    STDERR "--time expects a finite number, got 'nan'")
# Every model under ../shared/data that Zahir reads (meshes, MD2, skinned .glb): every family, valid JSON and SVG
# (skips when the folder is absent).
find_program(ZAHIR_XMLLINT xmllint)
# Debug and the sanitizer build (also Debug, at -O1) leave out files over 10 MB (run_lines_all.cmake says why).
set(lines_all_max "")
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    set(lines_all_max -DMAX_BYTES=10000000)
endif()
add_test(NAME cli.lines_every_model COMMAND ${CMAKE_COMMAND} -DZAHIR=$<TARGET_FILE:zahir_cli>
    -DDATA=${ZAHIR_SHARED_DATA_DIR} -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli-lines-all ${lines_all_max}
    "-DXMLLINT=${ZAHIR_XMLLINT}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_lines_all.cmake)
set_tests_properties(cli.lines_every_model PROPERTIES LABELS cli)
zahir_cli_test(lines_svg_strokes ARGS lines ${spot} -o ${lines_out}/spot-strokes.svg --lines silhouette,suggestive
    --spline bspline --line-width 3 --line-color silhouette:255,0,0 --fade --force CODE 0
    OUTPUT ${lines_out}/spot-strokes.svg EXPECT_OUTPUT "<g id=\"suggestive\".*<g id=\"silhouette\"[^<]*<path d=\"M[0-9][^\"]*\" fill=\"#ff0000\"")
zahir_cli_test(lines_bad_hidden ARGS lines ${spot} -o ${lines_out}/x.svg --hidden dotted CODE 2
    STDERR "--hidden must be none, dashed or faint, got 'dotted'")
zahir_cli_test(lines_bad_line_width ARGS lines ${spot} -o ${lines_out}/x.svg --line-width bogus:3 CODE 2
    STDERR "--line-width expects PX or FAMILY:PX")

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
# --- vertex-animated surfaces: MD2 info and export (tests/data/md2/tetra.md2 is test_md2.cpp's synthetic file) ---
# info's orientation for .md2 and .glb too (issue 17): the tetrahedron, Fox and CesiumMan are closed and outward.
zahir_cli_test(info_md2_orientation ARGS info ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 CODE 0
    JSON "orientation=outward;orientation_components.outward=1;orientation_components.inward=0")
zahir_cli_test(info_gltf_orientation ARGS info ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf CODE 0
    JSON "orientation=open;orientation_components.outward=0")
# Morph targets (issue 17): MorphTriangle.gltf is test_gltf_morph.cpp's triangle, two targets, a LINEAR weights clip.
zahir_cli_test(info_gltf_morph ARGS info ${ZAHIR_TEST_DATA_DIR}/gltf/MorphTriangle.gltf CODE 0
    JSON "morph_targets=2;morph_meshes=1;animates_weights=ON;animations.0.weight_channels=1;animations.0.ignored_channels=0")
zahir_cli_test(info_md2_tetra ARGS info ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 CODE 0
    JSON "format=md2;vertices=4;file_vertices=4;duplicated_vertices=0;faces=4;frames=3;frame_names.2=run1;animations.0.name=wave;animations.0.frames=2;animations.1.name=run;animations.1.first_frame=2;skins.0=models/test/skin.pcx;skin_decoded=OFF;gl_commands.strips=1;gl_commands.fans=1")
zahir_cli_test(info_md2_truncated ARGS info ${ZAHIR_TEST_DATA_DIR}/bad/truncated.md2 CODE 2
    STDERR "truncated.md2: byte 100: truncated: the header says the file ends at byte 448")
zahir_cli_test(export_help ARGS export --help CODE 0 STDOUT "--interpolation")
zahir_cli_test(export_no_output ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 CODE 2 STDERR "missing -o OUT")
zahir_cli_test(export_time_and_frame ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --time 1 --frame 2 -o x.ply
    CODE 2 STDERR "--time or --frame, not both")
zahir_cli_test(export_unknown_animation ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --animation walk -o x.ply
    CODE 2 STDERR "no animation 'walk' \\(there are: wave, run\\)")
zahir_cli_test(export_frame_range ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --animation wave --frame 2 -o x.ply
    CODE 2 STDERR "--frame 2 is beyond the 2 frames of 'wave'")
zahir_cli_test(export_bad_interpolation ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --interpolation cubic -o x.ply
    CODE 2 STDERR "linear or catmull-rom, got 'cubic'")
zahir_cli_test(export_overwrite_input ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 -o ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2
    CODE 2 STDERR "is an input of this command")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
zahir_cli_test(export_md2_time ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --animation wave --time 0.05
    --interpolation catmull-rom --force -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/tetra_wave.obj
    CODE 0 STDOUT "wrote .*tetra_wave.obj: 4 vertices, 4 faces, 'wave' at t = 0.05 s")
zahir_cli_test(export_md2_frame ARGS export ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --frame 2 --force
    -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/tetra_2.ply CODE 0 STDOUT "'all frames' at t = 0.2 s")
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/md2)
    set(d ${ZAHIR_SHARED_DATA_DIR}/md2)
    zahir_cli_test(shared_sydney ARGS info ${d}/sydney/sydney.md2 CODE 0
        JSON "vertices=352;file_vertices=342;duplicated_vertices=10;faces=679;file_triangles=679;texture_coordinates=456;frames=198;gl_commands.words=3326;animations.0.name=stand;animations.0.frames=40;animations.15.name=death;skin_decoded=ON;frame_names.0=stand1")
    zahir_cli_test(shared_faerie ARGS info ${d}/faerie/faerie.md2 CODE 0
        JSON "vertices=376;file_vertices=366;duplicated_vertices=10;faces=654;file_triangles=654;texture_coordinates=487;frames=198;animations.3.name=pain;animations.3.frames=12;animations.15.name=death;skin_decoded=ON")
    zahir_cli_test(shared_sydney_export ARGS export ${d}/sydney/sydney.md2 --animation run --time 0.25 --force
        -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/sydney_run.ply CODE 0 STDOUT "352 vertices, 679 faces, 'run' at t = 0.25 s"
        STDERR "sydney.md2: warning: 10 vertices duplicated so that 6 triangles are kept")
endif()

# --- zahir animate: the time-stepping loop, writing meshes (here) or pictures (render_tests.cmake) ---------------
zahir_cli_test(animate_help ARGS animate --help CODE 0 STDOUT "--apng OUT.png.*--gif OUT.gif.*--duration S.*--size WxH")
zahir_cli_test(animate_no_output ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 CODE 2
    STDERR "missing -o DIR, --apng OUT.png or --gif OUT.gif")
zahir_cli_test(animate_mesh_and_apng ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 -o x --mesh ply --apng x.png
    CODE 2 STDERR "--apng draws pictures")
zahir_cli_test(animate_mesh_and_gif ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 -o x --mesh ply --gif x.gif
    CODE 2 STDERR "--gif draws pictures")
zahir_cli_test(animate_refuses_gif ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2
    --gif ${ZAHIR_TEST_DATA_DIR}/../cli/existing.json CODE 2 STDERR "exists; pass --force")
zahir_cli_test(animate_gif_is_apng ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --apng same.out --gif same.out
    CODE 2 STDERR "--apng and --gif name the same file")
zahir_cli_test(animate_mesh_and_style ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 -o x --mesh ply --style toon
    CODE 2 STDERR "--style draws pictures")
zahir_cli_test(animate_mesh_no_dir ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --mesh ply CODE 2
    STDERR "--mesh needs -o DIR")
zahir_cli_test(animate_bad_style ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 -o x --style oil CODE 2
    STDERR "unknown style 'oil'")
zahir_cli_test(animate_gltf_interpolation ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf -o x
    --interpolation linear CODE 2 STDERR "--interpolation is for keyframe files")
zahir_cli_test(animate_gltf_bad_clip ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf -o x --animation 3
    CODE 2 STDERR "SimpleSkin.gltf has no animation '3' \\(1 animations")
zahir_cli_test(animate_md2_skinning ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 -o x --skinning dqs CODE 2
    STDERR "--skinning is for glTF files")
zahir_cli_test(animate_refuses_apng ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2
    --apng ${ZAHIR_TEST_DATA_DIR}/../cli/existing.json CODE 2 STDERR "exists; pass --force")
zahir_cli_test(animate_both ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 -o x --mesh ply --frames 3 --duration 1
    CODE 2 STDERR "--duration or --frames, not both")
zahir_cli_test(animate_md2 ARGS animate ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 --animation wave --fps 20 --mesh off --force
    --interpolation catmull-rom -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/tetra_wave CODE 0
    STDOUT "wrote 4 frames of 'wave' to .*tetra_wave \\(20 fps\\)")
zahir_cli_test(animate_frame_check ARGS info ${CMAKE_CURRENT_BINARY_DIR}/cli_out/tetra_wave/frame_0003.off CODE 0
    JSON "vertices=4;faces=4")
set_tests_properties(cli.animate_frame_check PROPERTIES DEPENDS cli.animate_md2)
zahir_cli_test(export_gltf ARGS export ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --animation 0 --time 1 --force
    -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/simpleskin_export.ply CODE 0
    STDOUT "wrote .*simpleskin_export.ply: 10 vertices, 8 faces, 'clip 0' at t = 1 s")
zahir_cli_test(export_gltf_frame ARGS export ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --frame 1 -o x.ply CODE 2
    STDERR "--frame is for keyframe files")
zahir_cli_test(animate_gltf_mesh ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --animation 0 --frames 3
    --fps 2 --mesh ply --force -o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/simpleskin_frames CODE 0
    STDOUT "wrote 3 frames of 'clip 0' to .*simpleskin_frames \\(2 fps\\)")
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
        JSON "format=glb;orientation=outward;orientation_components.outward=1;vertices=1728;faces=576;joints=24;animations.0.name=Survey;animations.1.name=Walk;animations.2.name=Run")
    zahir_cli_test(shared_cesiumman ARGS info ${d}/cesiumman/CesiumMan.glb CODE 0
        JSON "vertices=3273;faces=4672;joints=19;animations.0.index=0")
    zahir_cli_test(pose_fox_walk ARGS pose ${d}/fox/Fox.glb --animation Walk --time 0.4 --skinning dqs --weld --force
        -o ${zahir_cli_out}/fox_walk.ply CODE 0)
    zahir_cli_test(pose_cesiumman_index ARGS pose ${d}/cesiumman/CesiumMan.glb --animation 0 --time 1 --force
        -o ${zahir_cli_out}/cesiumman.obj CODE 0)
endif()

# zahir tam: a tonal art map as PNG files (small, so the debug build makes it in seconds).
zahir_cli_test(tam_help ARGS tam --help CODE 0 STDOUT "tonal art map.*--tones")
zahir_cli_test(tam_no_output ARGS tam CODE 2 STDERR "tam: missing -o DIR")
zahir_cli_test(tam_bad_tones ARGS tam -o ${CMAKE_CURRENT_BINARY_DIR}/cli-tam --tones 0.5,0.3 CODE 2 STDERR "tone targets must increase")
zahir_cli_test(tam_bad_size ARGS tam -o ${CMAKE_CURRENT_BINARY_DIR}/cli-tam --size 100 CODE 2 STDERR "power of two")
zahir_cli_test(tam_small ARGS tam -o ${CMAKE_CURRENT_BINARY_DIR}/cli-tam --size 32 --levels 2 --tones 0.2,0.5 --force
    CODE 0 STDOUT "tam-0-0.png.*tam-1-1.png.*tam-sheet.png" OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cli-tam/tam-sheet.png)
