# zahir render and zahir gallery, run as a user runs them. Those that draw need a GL context: they are labelled
# gl and reported as skipped when the tool says it cannot make one.

zahir_cli_test(render_help ARGS render --help CODE 0 STDOUT "--style.*--background")
zahir_cli_test(gallery_help ARGS help gallery CODE 0 STDOUT "NAME-STYLE.png")
set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)
set(spot_texture ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_texture.png)
zahir_cli_test(render_no_output ARGS render ${spot} CODE 2 STDERR "render: missing -o OUT.png")
zahir_cli_test(render_bad_style ARGS render ${spot} -o x.png --style watercolor CODE 2
    STDERR "unknown style 'watercolor'")
zahir_cli_test(render_bad_size ARGS render ${spot} -o x.png --size 10by10 CODE 2 STDERR "--size expects")
zahir_cli_test(render_zero_size ARGS render ${spot} -o x.png --size 0x10 CODE 2 STDERR "--size expects WxH")
zahir_cli_test(render_bad_background ARGS render ${spot} -o x.png --background 1,2,3 CODE 2
    STDERR "--background expects 4 numbers")
zahir_cli_test(render_background_range ARGS render ${spot} -o x.png --background 1,2,3,256 CODE 2
    STDERR "--background expects four integers 0-255")
zahir_cli_test(render_bad_eye ARGS render ${spot} -o x.png --eye 1,2 CODE 2 STDERR "--eye expects 3 numbers")
zahir_cli_test(render_bad_fov ARGS render ${spot} -o x.png --fov 180 CODE 2 STDERR "--fov must be between")
zahir_cli_test(render_unknown_option ARGS render ${spot} -o x.png --colour red CODE 2
    STDERR "unknown option '--colour'")
zahir_cli_test(render_textured_no_uvs ARGS render ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off -o x.png --style textured
    CODE 2 STDERR "tetrahedron.off: textured style: the mesh has no texture coordinates")
zahir_cli_test(render_textured_no_map_kd ARGS render ${spot} -o x.png --style textured CODE 2
    STDERR "spot_triangulated.obj: textured style: material 'default' has no map_Kd")
zahir_cli_test(render_textured_missing_png ARGS render ${spot} -o x.png --style textured --texture /nonexistent/t.png
    CODE 2 STDERR "/nonexistent/t.png: no such file")
zahir_cli_test(render_missing_file ARGS render /nonexistent/cow.obj -o x.png CODE 2 STDERR "no such file")

set(out ${CMAKE_CURRENT_BINARY_DIR}/cli-render)
file(MAKE_DIRECTORY ${out})
function(zahir_cli_gl_test name)
    zahir_cli_test(${name} ${ARGN})
    set_tests_properties(cli.${name} PROPERTIES LABELS "cli;gl" SKIP_REGULAR_EXPRESSION "cannot render: no")
    if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
        # Mesa's llvmpipe leak at exit, which LeakSanitizer cannot attribute (see tests/gl/gl_tests.cmake).
        set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
endfunction()
zahir_cli_gl_test(render_spot ARGS render ${spot} -o ${out}/spot-toon.png --style toon --size 96x64
    --azimuth -150 --elevation=-10 --force CODE 0)
zahir_cli_gl_test(render_spot_transparent ARGS render ${spot} -o ${out}/spot-edges.png --style edges --size 64x64
    --eye 2,1,-3 --target 0,0,0 --up 0,1,0 --fov 40 --samples 1 --background 0,0,0,0 --force CODE 0)
zahir_cli_test(render_unwritable ARGS render ${spot} -o /nonexistent/dir/x.png --size 16x16 CODE 2
    STDERR "/nonexistent/dir/x.png: folder /nonexistent/dir does not exist")
zahir_cli_gl_test(lines_depth_visibility ARGS lines ${spot} -o ${out}/spot-lines-depth.json --visibility depth
    --lines silhouette,suggestive --force CODE 0 OUTPUT ${out}/spot-lines-depth.json
    EXPECT_OUTPUT "\"visible\": \\[[^]]*false")
zahir_cli_gl_test(gallery_spot ARGS gallery ${spot} -o ${out}/gallery --name s --size 64x64 --texture ${spot_texture}
    --force CODE 0 STDOUT "s-phong.png.*s-gooch.png.*s-toon.png.*s-textured.png.*s-normals.png.*s-depth.png.*s-edges.png.*s-lines.png.*s-hatching.png")
# Hatching generates the default tonal art map (a few seconds in release, a minute or two in a debug build).
zahir_cli_gl_test(render_spot_hatching ARGS render ${spot} -o ${out}/spot-hatching.png --style hatching --size 64x64
    --force CODE 0 OUTPUT ${out}/spot-hatching.png)
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/static/bob)
    zahir_cli_gl_test(render_bob_textured ARGS render ${ZAHIR_SHARED_DATA_DIR}/static/bob/bob_tri.obj
        -o ${out}/bob-textured.png --style textured --size 64x64 --force CODE 0)
endif()
# Without --force nothing the user has is replaced: an existing file, or an input.
zahir_cli_test(render_refuses_existing ARGS render ${spot} -o ${ZAHIR_TEST_DATA_DIR}/../cli/existing.json --size 16x16
    CODE 2 STDERR "exists; pass --force")
zahir_cli_test(render_refuses_input ARGS render ${spot} -o ${spot_texture} --texture ${spot_texture} --force --size 16x16
    CODE 2 STDERR "is an input of this command")

# No EGL vendor (GLVND finds no driver): the tool says why it cannot render, in one line, exit 2.
add_test(NAME cli.render_no_context
    COMMAND ${CMAKE_COMMAND} -E env __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/vendor.json
            $<TARGET_FILE:zahir_cli> render ${spot} -o ${out}/never.png)
set_tests_properties(cli.render_no_context PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "^zahir: cannot render: no OpenGL 4.5 core context: device: [^\n]*; surfaceless: [^\n]*\n$")
add_test(NAME cli.render_bad_platform_variable
    COMMAND ${CMAKE_COMMAND} -E env ZAHIR_EGL_PLATFORM=x11 $<TARGET_FILE:zahir_cli> render ${spot} -o ${out}/never.png)
set_tests_properties(cli.render_bad_platform_variable PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "cannot render: ZAHIR_EGL_PLATFORM: unknown platform 'x11'")

# Strokes (--lines): refusals before any context is made, then drawings with each curve and hidden style.
zahir_cli_test(render_lines_bad_spline ARGS render ${spot} -o x.png --lines silhouette --spline nurbs CODE 2
    STDERR "--spline must be none, catmull-rom, catmull-rom-uniform or bspline, got 'nurbs'")
zahir_cli_test(render_lines_with_edges ARGS render ${spot} -o x.png --style edges --lines silhouette CODE 2
    STDERR "--lines does not combine with --style edges")
zahir_cli_test(render_lines_unknown_family ARGS render ${spot} -o x.png --lines silhouette,ridgez CODE 2
    STDERR "render: unknown line family 'ridgez'")
zahir_cli_test(render_lines_hidden_without_visibility ARGS render ${spot} -o x.png --lines silhouette
    --visibility none --hidden faint CODE 2 STDERR "--hidden dashed or faint needs --visibility raycast or depth")
zahir_cli_test(render_lines_bad_color ARGS render ${spot} -o x.png --lines silhouette --line-color ridgez:1,2,3 CODE 2
    STDERR "--line-color expects FAMILY:R,G,B, got 'ridgez:1,2,3'")
zahir_cli_test(render_lines_bad_width ARGS render ${spot} -o x.png --lines silhouette --line-width 0 CODE 2
    STDERR "--line-width must be from")
zahir_cli_gl_test(render_spot_gooch_lines ARGS render ${spot} -o ${out}/spot-gooch-lines.png --style gooch
    --lines silhouette,suggestive --spline catmull-rom --fade --size 96x96 --azimuth -150 --force CODE 0)
zahir_cli_gl_test(render_spot_strokes_depth ARGS render ${spot} -o ${out}/spot-strokes.png --style lines
    --lines silhouette,suggestive --visibility depth --hidden dashed --spline bspline --taper 6 --cap flat
    --width-by depth --line-color 0,0,128 --size 96x96 --force CODE 0)
zahir_cli_gl_test(gallery_spot_lines ARGS gallery ${spot} -o ${out}/gallery-lines --name l --size 48x48
    --lines silhouette --force CODE 0 STDOUT "l-toon.png.*l-edges.png.*l-lines.png")
zahir_cli_gl_test(lines_svg_depth ARGS lines ${spot} -o ${out}/spot-depth.svg --lines silhouette
    --visibility depth --hidden faint --size 96x96 --force CODE 0 OUTPUT ${out}/spot-depth.svg
    EXPECT_OUTPUT "<g id=\"silhouette_hidden\".*<g id=\"silhouette\"")
# zahir animate rendering PNG frames, an APNG and a GIF (run_animate.cmake checks sizes, that frames differ, the
# chunks and blocks; gifsicle, when installed, decodes the GIF).
find_program(ZAHIR_GIFSICLE gifsicle)
function(zahir_animate_test name input frames)
    string(REPLACE ";" "|" extra "${ARGN}")
    add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DZAHIR=$<TARGET_FILE:zahir_cli> -DINPUT=${input}
             -DOUT_DIR=${out}/${name} -DFRAMES=${frames} -DWIDTH=64 -DHEIGHT=48 "-DEXTRA=${extra}"
             "-DGIFSICLE=$<$<BOOL:${ZAHIR_GIFSICLE}>:${ZAHIR_GIFSICLE}>"
             -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_animate.cmake)
    set_tests_properties(cli.${name} PROPERTIES LABELS "cli;gl" SKIP_REGULAR_EXPRESSION "cannot render: no")
    if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
        set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
endfunction()
# SimpleSkin bends its strip over 5.5 s: 3 frames at 1 fps differ.
zahir_animate_test(animate_simpleskin_png ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf 3 --fps 1 --style gooch
    --azimuth 0 --elevation 0)
# Strokes over every frame, extracted again at each time (the strip's silhouette moves as it bends).
zahir_animate_test(animate_simpleskin_lines ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf 3 --fps 1 --style gooch
    --lines silhouette,boundary --spline catmull-rom --azimuth 0 --elevation 0)
zahir_cli_test(animate_lines_with_mesh ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf -o never --mesh ply
    --lines silhouette CODE 2 STDERR "--lines draws pictures; it does not go with --mesh")
zahir_cli_test(animate_lines_with_edges ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf -o never --style edges
    --lines silhouette CODE 2 STDERR "--lines does not combine with --style edges")
# tetra.md2's 'wave' moves one vertex between its two keys.
zahir_animate_test(animate_tetra_png ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 3 --animation wave --fps 20 --style edges)
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/md2/sydney)
    zahir_animate_test(animate_sydney_png ${ZAHIR_SHARED_DATA_DIR}/md2/sydney/sydney.md2 4 --animation run
        --style textured --azimuth 60)
endif()
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/skinned/fox)
    zahir_animate_test(animate_fox_png ${ZAHIR_SHARED_DATA_DIR}/skinned/fox/Fox.glb 4 --animation Walk --fps 6
        --style textured)
endif()
# Hatching on moving surfaces: the stroke coordinates are made once (a skinned mesh's bind pose, an MD2's first
# frame) and carried by the motion; a small map from cli.tam_small keeps the debug build quick.
set_tests_properties(cli.tam_small PROPERTIES FIXTURES_SETUP small_tam)
zahir_animate_test(animate_tetra_hatching ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2 3 --animation wave --fps 20
    --style hatching --tam ${CMAKE_CURRENT_BINARY_DIR}/cli-tam)
set_tests_properties(cli.animate_tetra_hatching PROPERTIES FIXTURES_REQUIRED small_tam)
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/skinned/fox)
    zahir_animate_test(animate_fox_hatching ${ZAHIR_SHARED_DATA_DIR}/skinned/fox/Fox.glb 3 --animation Walk --fps 6
        --style hatching --tam ${CMAKE_CURRENT_BINARY_DIR}/cli-tam)
    set_tests_properties(cli.animate_fox_hatching PROPERTIES FIXTURES_REQUIRED small_tam)
endif()
zahir_cli_gl_test(animate_textured_no_uvs ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf -o ${out}/never
    --style textured CODE 2 STDERR "SimpleSkin.gltf: textured style: the mesh has no texture coordinates")

# Animated inputs at one instant: a skinned glTF and an MD2 (bundled), through render, gallery and lapped.
set(simpleskin ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf)
set(tetra_md2 ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2)
zahir_cli_gl_test(render_gltf_at_time ARGS render ${simpleskin} --time 2.5 -o ${out}/simpleskin.png --style gooch
    --size 64x64 --force CODE 0 OUTPUT ${out}/simpleskin.png)
zahir_cli_gl_test(render_md2 ARGS render ${tetra_md2} -o ${out}/tetra-md2.png --size 64x64 --force CODE 0
    OUTPUT ${out}/tetra-md2.png)
# A Z-up MD2 exported and loaded again renders the same picture (issue 17 point 4; tests/cli/run_up_axis.cmake).
if(EXISTS ${ZAHIR_SHARED_DATA_DIR}/md2/sydney)
    add_test(NAME cli.up_axis_md2_export COMMAND ${CMAKE_COMMAND} -DMODE=export -DZAHIR=$<TARGET_FILE:zahir_cli>
        -DMD2=${ZAHIR_SHARED_DATA_DIR}/md2/sydney/sydney.md2 -DOUT=${out}/up-axis-export
        -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_up_axis.cmake)
    set_tests_properties(cli.up_axis_md2_export PROPERTIES LABELS "cli;gl" SKIP_REGULAR_EXPRESSION "cannot render: no")
    if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
        set_tests_properties(cli.up_axis_md2_export PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
endif()
zahir_cli_gl_test(gallery_gltf ARGS gallery ${simpleskin} --time 1 -o ${out}/gallery-gltf --size 48x48 --force CODE 0
    STDOUT "SimpleSkin-gooch.png")
zahir_cli_test(render_time_on_static ARGS render ${spot} --time 1 -o x.png CODE 2
    STDERR "render: --animation and --time are for animated inputs")

# --device gpu (issue 22): the GPU frame path gives the CPU's lines, byte for byte in JSON and SVG
# (tests/cli/run_device_lines.cmake); families it lacks and a bad device are refused.
add_test(NAME cli.lines_device_gpu COMMAND ${CMAKE_COMMAND} -DZAHIR=$<TARGET_FILE:zahir_cli> -DMODEL=${spot}
    -DOUT=${out}/device -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_device_lines.cmake)
set_tests_properties(cli.lines_device_gpu PROPERTIES LABELS "cli;gl" SKIP_REGULAR_EXPRESSION "cannot use the GPU: no")
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    set_tests_properties(cli.lines_device_gpu PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
zahir_cli_test(lines_device_ridge ARGS lines ${spot} -o x.json --device gpu --lines silhouette,ridge CODE 2
    STDERR "lines: --device gpu computes silhouette, suggestive and suggestive_highlight, not 'ridge'")
zahir_cli_test(lines_device_default ARGS lines ${spot} -o x.json --device gpu CODE 2 STDERR "not 'boundary'")
zahir_cli_test(lines_device_bad ARGS lines ${spot} -o x.json --device tpu CODE 2
    STDERR "--device must be cpu or gpu, got 'tpu'")
zahir_cli_test(lines_device_ortho ARGS lines ${spot} -o x.json --device gpu --lines silhouette --projection orthographic
    CODE 2 STDERR "--device gpu needs a perspective view")
