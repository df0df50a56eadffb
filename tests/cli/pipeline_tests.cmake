# zahir run (issue 20): pipelines from files, checked before any work; --print-pipeline round trips; shards,
# manifests and resume. The scenarios are in run_pipeline.cmake; those that draw are labelled gl and skipped when
# the tool cannot make a GL context.

set(pipeline_dir ${CMAKE_CURRENT_BINARY_DIR}/cli-pipeline)
function(zahir_pipeline_test name mode)
    cmake_parse_arguments(T "" "PIPELINE;EXPECT;EXT" "ARGS;SIDE" ${ARGN})
    string(REPLACE ";" "|" args "${T_ARGS}")
    string(REPLACE ";" "|" side "${T_SIDE}")
    add_test(NAME cli.pipeline_${name}
        COMMAND ${CMAKE_COMMAND} -DZAHIR=$<TARGET_FILE:zahir_cli> -DMODE=${mode} -DDIR=${pipeline_dir}/${name}
                "-DARGS=${args}" "-DSIDE=${side}" -DEXT=${T_EXT} -DPIPELINE=${T_PIPELINE} "-DEXPECT=${T_EXPECT}"
                -DBUNDLED=${ZAHIR_BUNDLED_DATA_DIR} -DDATA=${ZAHIR_TEST_DATA_DIR} -DSHARED=${ZAHIR_SHARED_DATA_DIR}
                -DSOURCE=${PROJECT_SOURCE_DIR}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_pipeline.cmake)
    set_tests_properties(cli.pipeline_${name} PROPERTIES LABELS "cli;gl" SKIP_REGULAR_EXPRESSION "cannot render: no")
    if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
        # Mesa's llvmpipe leak at exit, which LeakSanitizer cannot attribute (see tests/gl/gl_tests.cmake).
        set_tests_properties(cli.pipeline_${name} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
endfunction()

# Hostile pipeline files: exit 2, FILE:LINE: key 'KEY' named, nothing written.
set(hostile ${ZAHIR_TEST_DATA_DIR}/hostile/pipelines)
zahir_pipeline_test(bad_toml hostile PIPELINE ${hostile}/bad_toml.toml EXPECT "pipeline.toml:4: not TOML: ")
zahir_pipeline_test(unknown_key hostile PIPELINE ${hostile}/unknown_key.toml
    EXPECT "pipeline.toml:4: key 'sise': unknown key in \\[camera\\]")
zahir_pipeline_test(wrong_type hostile PIPELINE ${hostile}/wrong_type.toml
    EXPECT "pipeline.toml:5: key 'samples': expects an integer, got boolean")
zahir_pipeline_test(bad_value hostile PIPELINE ${hostile}/bad_value.toml
    EXPECT "pipeline.toml:5: key 'lines': unknown line family 'ridgez'")
zahir_pipeline_test(missing_input hostile PIPELINE ${hostile}/missing_input.toml
    EXPECT "pipeline.toml:2: key 'files': .*no_such_model.obj: no such file")
zahir_pipeline_test(unwritable_output hostile PIPELINE ${hostile}/unwritable_output.toml
    EXPECT "pipeline.toml:5: key 'output': .*spot_triangulated.obj.* not a folder")
zahir_pipeline_test(impossible_views hostile PIPELINE ${hostile}/impossible_views.toml
    EXPECT "pipeline.toml:5: key 'orbit': does not go with 'eye'")
zahir_pipeline_test(same_name hostile PIPELINE ${hostile}/same_name.toml
    EXPECT "pipeline.toml:6: key 'output': .*spot_triangulated.png would be written by job spot_triangulated/0/front and by job spot_triangulated/0/back")
zahir_pipeline_test(time_of_static hostile PIPELINE ${hostile}/time_of_static.toml
    EXPECT "pipeline.toml:3: key 'times': .*spot_triangulated.obj is one mesh")
# What would fail only once a job draws, found before any work.
zahir_pipeline_test(eye_at_target hostile PIPELINE ${hostile}/eye_at_target.toml
    EXPECT "pipeline.toml:6: key 'target': is the eye's point")
zahir_pipeline_test(up_along_view hostile PIPELINE ${hostile}/up_along_view.toml
    EXPECT "pipeline.toml:7: key 'up': is along the view direction")
zahir_pipeline_test(missing_texture hostile PIPELINE ${hostile}/missing_texture.toml
    EXPECT "pipeline.toml:6: key 'texture': .*no_such_texture.png: no such file")
zahir_pipeline_test(missing_tam hostile PIPELINE ${hostile}/missing_tam.toml
    EXPECT "pipeline.toml:7: key 'tam': .*no_such_tam: not a folder")
zahir_pipeline_test(missing_lapped_texture hostile PIPELINE ${hostile}/missing_lapped_texture.toml
    EXPECT "pipeline.toml:6: key 'texture': .*no_such_patch.png: no such file")
zahir_pipeline_test(frames_folder_is_file hostile PIPELINE ${hostile}/frames_folder_is_file.toml
    EXPECT "pipeline.toml:6: key 'output': .*spot_triangulated.obj: exists and is not a folder")
zahir_pipeline_test(animate_with_times hostile PIPELINE ${hostile}/animate_with_times.toml
    EXPECT "pipeline.toml:4: key 'times': does not go with \\[\\[animate\\]\\]")
zahir_pipeline_test(bad_uv_out hostile PIPELINE ${hostile}/bad_uv_out.toml
    EXPECT "pipeline.toml:5: key 'uv_out': .*ply: write obj")
zahir_pipeline_test(curvature_of_animated hostile PIPELINE ${hostile}/curvature_of_animated.toml
    EXPECT "pipeline.toml:5: key 'output': .*faerie.md2 is animated")
zahir_pipeline_test(ortho_lines hostile PIPELINE ${hostile}/ortho_lines.toml
    EXPECT "pipeline.toml:6: key 'projection': --lines apparent_ridge does not go with --projection orthographic")

# --print-pipeline: zahir run on what it prints writes the bytes the command writes.
set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)
zahir_pipeline_test(roundtrip_render roundtrip EXT png ARGS render ${spot} --style toon --size 96x64 --azimuth -150
    --elevation=-10 --samples 2 --background 10,20,30,255 --bands 4 --lines silhouette,suggestive --line-width 1.5
    --line-color silhouette:255,0,0 --orient keep)
zahir_pipeline_test(roundtrip_render_eye roundtrip EXT png ARGS render ${spot} --style gooch --size 64x64
    --eye 2,1,3 --up 0,1,0 --fov 40 --lines silhouette,crease --crease-angle 40 --fade --taper 3 --cap flat)
zahir_pipeline_test(roundtrip_lines_svg roundtrip EXT svg ARGS lines ${spot} --lines silhouette,boundary,crease
    --hidden dashed --size 200x100 --spline catmull-rom --line-spacing 3 --width-by depth)
zahir_pipeline_test(roundtrip_lines_json roundtrip EXT json ARGS lines ${spot} --lines silhouette,suggestive
    --sug-thresh 0.02 --visibility none --azimuth 75)
# Per-family widths: line_width as a table of FAMILY = PX.
zahir_pipeline_test(roundtrip_line_widths roundtrip EXT svg ARGS lines ${spot} --lines silhouette,crease
    --line-width silhouette:4/crease:1 --size 160x120)
# Lines of an orthographic camera (the view direction at every point; tests/unit/test_ortho_lines.cpp checks
# the answers).
zahir_pipeline_test(roundtrip_lines_ortho roundtrip EXT json ARGS lines ${spot} --lines silhouette,suggestive,ridge
    --visibility raycast --projection orthographic --elevation 20)
zahir_pipeline_test(roundtrip_animate roundtrip EXT frames SIDE --apng png --gif gif ARGS animate
    ${ZAHIR_SHARED_DATA_DIR}/md2/faerie/faerie.md2 --animation run --style toon --size 32x32 --samples 1 --frames 2
    --fps 10 --lines silhouette --azimuth 60 --clamp --interpolation catmull-rom --background 0,0,0,0)
zahir_pipeline_test(roundtrip_animate_mesh roundtrip EXT frames ARGS animate ${ZAHIR_SHARED_DATA_DIR}/md2/faerie/faerie.md2
    --mesh ply --frames 2 --source-fps 12)
# Drawn a second time by their commands in one process (costly under ASan, whose build runs the others).
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    zahir_pipeline_test(roundtrip_lapped roundtrip EXT png SIDE --uv-out obj ARGS lapped
        ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off --size 32x32 --samples 1 --seed 7 --field axis:0,1,0 --scale 0.8
        --max-stretch 3 --smooth 4 --elevation 30 --projection orthographic)
    zahir_pipeline_test(roundtrip_render_ortho roundtrip EXT png ARGS render
        ${ZAHIR_SHARED_DATA_DIR}/md2/faerie/faerie.md2 --frame 3 --style toon --bands 5 --light 1,1,0 --size 48x32
        --samples 1 --projection orthographic --ortho-height 60 --elevation 40)
    zahir_pipeline_test(ortho_differs ortho ARGS render ${spot} --style toon --size 32x32 --samples 1)
endif()
zahir_pipeline_test(roundtrip_curvature roundtrip EXT ply ARGS curvature ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off
    --smooth-edges 0.5 --ascii --up-axis z)
zahir_pipeline_test(roundtrip_export roundtrip EXT ply ARGS export ${ZAHIR_SHARED_DATA_DIR}/md2/faerie/faerie.md2
    --animation run --time 0.15 --interpolation catmull-rom --clamp)
# gallery: every style it draws (textured skipped: no UVs), the strokes over all but edges (a table of its own).
# The small map of cli.tam_small keeps hatching quick in the debug build; eight styles drawn twice are costly
# under ASan (13 s), whose build leaves it out as it does the lapped round trip.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    zahir_pipeline_test(roundtrip_gallery roundtrip EXT frames ARGS gallery ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off
        --size 24x24 --samples 1 --lines silhouette,crease --name tet --azimuth 20 --tam ${CMAKE_CURRENT_BINARY_DIR}/cli-tam)
    set_tests_properties(cli.pipeline_roundtrip_gallery PROPERTIES FIXTURES_REQUIRED small_tam)
endif()
# Every option of render, lines, animate, lapped, curvature and export has a key (the parsers list what they ask for).
add_test(NAME cli.pipeline_every_option_keyed COMMAND zahir_cli run --check-keys)
set_tests_properties(cli.pipeline_every_option_keyed PROPERTIES LABELS cli)
zahir_pipeline_test(roundtrip_md2 roundtrip EXT png ARGS render ${ZAHIR_SHARED_DATA_DIR}/md2/faerie/faerie.md2
    --style toon --size 64x64 --samples 1 --time 0.3)
# up_axis (issue 17): run must turn the model as lines does (the points of a turned Spot differ from Spot's).
zahir_pipeline_test(roundtrip_up_axis roundtrip EXT json ARGS lines ${spot} --lines silhouette --visibility none
    --up-axis z)

# Batches: shards under GNU parallel, kill and resume, a model that fails.
zahir_pipeline_test(shards shards PIPELINE ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_batch.toml)
zahir_pipeline_test(resume resume PIPELINE ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_batch.toml)
zahir_pipeline_test(frames frames PIPELINE ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_frames.toml)
zahir_pipeline_test(curvature curvature PIPELINE ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_curvature.toml)
zahir_pipeline_test(mixed mixed PIPELINE ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_mixed.toml)
zahir_pipeline_test(posed posed PIPELINE ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_posed.toml)
zahir_pipeline_test(bad_model badmodel PIPELINE ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_bad_model.toml)

# The shipped pipelines (examples/batch/), at 64x64.
file(GLOB shipped_pipelines ${PROJECT_SOURCE_DIR}/examples/batch/*.toml)
foreach(p IN LISTS shipped_pipelines)
    get_filename_component(stem ${p} NAME_WE)
    zahir_pipeline_test(shipped_${stem} shipped PIPELINE ${p})
endforeach()

# A fragment program from a file that does not compile: the driver's error at its line, exit 2, nothing written.
zahir_pipeline_test(bad_shader hostile PIPELINE ${hostile}/bad_shader.toml
    EXPECT "pipeline.toml:7: key 'shader': .*bad_shader.frag:5: .*u_undeclared")
zahir_pipeline_test(animation_of_static hostile PIPELINE ${hostile}/animation_of_static.toml
    EXPECT "pipeline.toml:3: key 'animation': .*spot_triangulated.obj is one mesh")
