# The tool misused, as a new user would, and at the edges of its writers (issue 21, points 11 to 15).

set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)
set(tetra_md2 ${ZAHIR_TEST_DATA_DIR}/md2/tetra.md2)
set(hostile ${ZAHIR_TEST_DATA_DIR}/hostile)
set(m ${CMAKE_CURRENT_BINARY_DIR}/cli-misuse)
file(MAKE_DIRECTORY ${m}/a_folder.json)
file(REMOVE ${m}/device.json)
file(CREATE_LINK /dev/null ${m}/device.json SYMBOLIC)

# --- 11: a full disk. The tool runs under `ulimit -f 1` (SIGXFSZ ignored), so a write past one block fails with
# EFBIG as on a full disk; or its standard output is /dev/full. Exit 2 naming the file, the old file kept, no
# temporary left (KEEP).
zahir_cli_test(full_disk_csv ARGS curvature ${spot} -o ${m}/full-csv/x.csv --force FILE_SIZE_LIMIT 1
    KEEP ${m}/full-csv/x.csv CODE 2 STDERR "full-csv/x.csv: write failed: File too large")
zahir_cli_test(full_disk_svg ARGS lines ${spot} -o ${m}/full-svg/x.svg --force FILE_SIZE_LIMIT 1
    KEEP ${m}/full-svg/x.svg CODE 2 STDERR "full-svg/x.svg: write failed: File too large")
zahir_cli_test(full_disk_ply ARGS export ${spot} -o ${m}/full-ply/x.ply --force FILE_SIZE_LIMIT 1
    KEEP ${m}/full-ply/x.ply CODE 2 STDERR "full-ply/x.ply: write failed: File too large")
zahir_cli_gl_test(full_disk_png ARGS render ${spot} -o ${m}/full-png/x.png --size 64x64 --force FILE_SIZE_LIMIT 1
    KEEP ${m}/full-png/x.png CODE 2 STDERR "full-png/x.png: write failed: File too large")
zahir_cli_gl_test(full_disk_gif ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --gif ${m}/full-gif/x.gif --frames 2 --size 160x160
    --style normals --azimuth 0 --elevation 0 --force FILE_SIZE_LIMIT 1 KEEP ${m}/full-gif/x.gif CODE 2 STDERR "full-gif/x.gif: write failed")
zahir_cli_gl_test(full_disk_apng ARGS animate ${ZAHIR_TEST_DATA_DIR}/gltf/SimpleSkin.gltf --apng ${m}/full-apng/x.png --frames 2 --size 48x48
    --style normals --force FILE_SIZE_LIMIT 1 KEEP ${m}/full-apng/x.png CODE 2 STDERR "full-apng/x.png: write failed")
zahir_cli_test(full_disk_stdout_json ARGS lines ${spot} -o - STDOUT_FILE /dev/full CODE 2
    STDERR "standard output: write failed: No space left on device")
zahir_cli_test(full_disk_stdout_info ARGS info ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off STDOUT_FILE /dev/full CODE 2
    STDERR "standard output: write failed")

# --- 12: --force replaces outputs only, never a file the command read (an MTL's texture, a frame).
file(MAKE_DIRECTORY ${m}/textured ${m}/frames)
file(WRITE ${m}/textured/model.obj "mtllib model.mtl\nusemtl skin\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 3/3 2/2\nf 1/1 2/2 4/3\nf 1/1 4/3 3/3\nf 2/2 3/3 4/1\n")
file(WRITE ${m}/textured/model.mtl "newmtl skin\nKd 1 1 1\nmap_Kd texture.png\n")
configure_file(${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_texture.png ${m}/textured/texture.png COPYONLY)
configure_file(${ZAHIR_TEST_DATA_DIR}/tetrahedron.off ${m}/frames/frame_0000.off COPYONLY)
configure_file(${ZAHIR_TEST_DATA_DIR}/tetrahedron.off ${m}/frames/frame_0001.off COPYONLY)
zahir_cli_test(force_keeps_mtl_texture ARGS render ${m}/textured/model.obj --style textured
    -o ${m}/textured/texture.png --force CODE 2 STDERR "texture.png: is an input of this command")
zahir_cli_test(force_keeps_frame ARGS export ${m}/frames -o ${m}/frames/frame_0000.off --force CODE 2
    STDERR "frame_0000.off: is an input of this command")
zahir_cli_test(force_keeps_frames_animate ARGS animate ${m}/frames --mesh off -o ${m}/frames --force CODE 2
    STDERR "frame_0000.off: is an input of this command")

# --- 13: coordinates beyond what float arithmetic keeps (a sphere of radius 1e20 lost its silhouettes and
# exited 0; curvature of a model 1e-8 across was all zeros): refused, naming the file and the limit.
zahir_cli_test(huge_coordinates_lines ARGS lines ${hostile}/tetrahedron_1e20.off -o - CODE 2
    STDERR "tetrahedron_1e20.off: coordinate 1e\\+20 is beyond \\+-1e\\+09, the largest")
zahir_cli_test(huge_coordinates_render ARGS render ${hostile}/tetrahedron_1e20.off -o ${m}/never.png --force CODE 2
    STDERR "tetrahedron_1e20.off: coordinate 1e\\+20 is beyond")
zahir_cli_test(tiny_model_curvature ARGS curvature ${hostile}/tetrahedron_1e-8.off -o - CODE 2
    STDERR "tetrahedron_1e-8.off: the model spans 2e-08, less than 1e-05, the smallest")

# --- 14: every output is checked before any work (here before the input is even read).
zahir_cli_test(output_folder_checked_first ARGS curvature /nonexistent/cow.obj -o ${m}/missing/x.csv --smooth 1
    CODE 2 STDERR "missing/x.csv: folder [^ ]*missing does not exist")
zahir_cli_test(output_is_folder_checked_first ARGS lines /nonexistent/cow.obj -o ${m}/a_folder.json CODE 2
    STDERR "a_folder.json: is a folder")
zahir_cli_test(output_format_checked_first ARGS export /nonexistent/cow.md2 -o ${m}/x.stl CODE 2
    STDERR "x.stl: unknown mesh format '.stl'")
zahir_cli_test(output_device_refused ARGS lines ${spot} -o ${m}/device.json --force CODE 2
    STDERR "device.json: exists and is not a regular file")

# --- 15: the misuse list.
zahir_cli_test(render_size_documented_max ARGS render ${spot} -o ${m}/never.png --size 16384x16384 CODE 2
    STDERR "--size expects WxH, whole numbers from 1 to 8192")
zahir_cli_test(render_size_samples_budget ARGS render ${spot} -o ${m}/never.png --size 8192x8192 CODE 2
    STDERR "8192x8192 pixels x 4 samples is 268435456 samples; at most 67108864")
zahir_cli_test(render_azimuth_nan ARGS render ${spot} -o ${m}/never.png --azimuth nan CODE 2
    STDERR "--azimuth expects a finite number, got 'nan'")
zahir_cli_test(lines_elevation_inf ARGS lines ${spot} -o - --elevation inf CODE 2
    STDERR "--elevation expects a finite number, got 'inf'")
zahir_cli_test(animate_fps_nan ARGS animate ${tetra_md2} -o ${m}/never --fps nan CODE 2
    STDERR "--fps expects a finite number, got 'nan'")
zahir_cli_test(binary_bytes_quoted ARGS info ${hostile}/binary_ply_named.obj CODE 2
    STDERR "vertex index '.x01.x02.xFE.xFF.x7F.x1B.31m' is not an integer")
zahir_cli_test(pose_needs_gltf ARGS pose ${tetra_md2} -o ${m}/never.ply CODE 2 STDERR "tetra.md2: needs a glTF file")
zahir_cli_test(lines_stdout_json ARGS lines ${spot} -o - --lines silhouette CODE 0 JSON "lines.0.type=silhouette")
zahir_cli_test(lines_stdout_svg ARGS lines ${spot} -o - --format svg CODE 0 STDOUT "^<\\?xml.*<svg ")
zahir_cli_test(lines_format_mismatch ARGS lines ${spot} -o ${m}/x.json --format svg CODE 2
    STDERR "--format svg but [^ ]*x.json is json")
zahir_cli_test(curvature_stdout_csv ARGS curvature ${ZAHIR_TEST_DATA_DIR}/tetrahedron.off -o - CODE 0
    STDOUT "^vertex,k1,k2,.*0,")
zahir_cli_test(render_stdout_refused ARGS render ${spot} -o - CODE 2 STDERR "a PNG goes to a file")
zahir_cli_test(export_stdout_refused ARGS export ${tetra_md2} -o - CODE 2 STDERR "a mesh goes to a file")
zahir_cli_test(repeated_value ARGS render ${spot} -o ${m}/never.png --azimuth 10 --azimuth 20 CODE 2
    STDERR "render: --azimuth is given twice")
zahir_cli_test(repeated_flag ARGS lines ${spot} -o - --force --force CODE 2 STDERR "lines: --force is given twice")
zahir_cli_test(output_and_alias ARGS curvature ${spot} -o ${m}/a.csv --output ${m}/b.csv CODE 2
    STDERR "give -o or --output, not both")
zahir_cli_test(eye_with_azimuth ARGS render ${spot} -o ${m}/never.png --eye 1,2,3 --azimuth 10 CODE 2
    STDERR "--eye places the camera; it does not go with --azimuth")
zahir_cli_test(eye_with_elevation_lines ARGS lines ${spot} -o - --eye 1,2,3 --elevation 10 CODE 2
    STDERR "it does not go with --elevation")
# Morph targets of the wrong size (issue 17): one line naming the file, exit 2.
zahir_cli_test(gltf_morph_weights_length ARGS info ${hostile}/morph_weights_length.gltf CODE 2
    STDERR "morph_weights_length.gltf: .*5 weights for 3 keys of the 2 morph targets of node 0 \\(6 expected\\)")
zahir_cli_test(gltf_morph_target_count ARGS lines ${hostile}/morph_target_count.gltf -o - CODE 2
    STDERR "morph_target_count.gltf: .*morph target 1 POSITION: 2 elements for 3 vertices")
zahir_cli_test(clip_warnings_selected_only ARGS lines ${hostile}/two_clips_ignored_channels.gltf --animation Bend
    -o - CODE 0 STDERR "animation 0 'Bend': 1 channels ignored" NOT_STDERR "animation 1")
zahir_cli_test(lapped_help_once ARGS lapped --help CODE 0 STDOUT "--texture PNG"
    NOT_STDOUT "  --texture PNG .*  --texture PNG |--bands|--lines")
zahir_cli_test(lapped_no_bands ARGS lapped ${spot} -o ${m}/never.png --bands 3 CODE 2 STDERR "unknown option '--bands'")
zahir_cli_test(animate_help_hatching ARGS animate --help CODE 0 STDOUT "--style STYLE +phong.*lines, hatching")
zahir_cli_test(help_line_colors ARGS lines --help CODE 0 STDOUT "silhouette, boundary 0,0,0;.*ridge 160,32,32;"
    NOT_STDOUT "black outlines")
zahir_cli_test(version ARGS --version CODE 0 STDOUT "^zahir ${PROJECT_VERSION}.$")
zahir_cli_test(full_disk_stdout_help ARGS lines --help STDOUT_FILE /dev/full CODE 2 STDERR "standard output: write failed")
