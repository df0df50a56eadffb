# Loader and I/O edges (issue 21, points 1-10) through the tool: each exited 2 with one line here only after
# the fix (before: a stack overflow, a hang, std::bad_alloc, exit 1, or invalid JSON). Files that cannot live in
# the source tree (a FIFO, a symbolic-link loop, 40 KB of brackets) are made at configure time in the build tree.
set(hostile ${ZAHIR_TEST_DATA_DIR}/hostile)
set(edges ${CMAKE_CURRENT_BINARY_DIR}/cli-io-edges)
file(MAKE_DIRECTORY ${edges})

# 1. 20,000 nested arrays in extras: tinygltf's recursive parser overflowed the stack (SIGSEGV).
string(REPEAT "[" 20000 open)
string(REPEAT "]" 20000 close)
file(READ ${hostile}/dot_buffer.gltf triangle)
string(REPLACE "\"version\":\"2.0\"}" "\"version\":\"2.0\",\"extras\":${open}${close}}" deep "${triangle}")
file(WRITE ${edges}/deep_extras.gltf "${deep}")
zahir_cli_test(edges_deep_json ARGS info ${edges}/deep_extras.gltf CODE 2 STDERR "more than 512 levels deep")

# 2. A buffer URI naming a FIFO blocked for ever; 7. "." (a directory) gave std::bad_alloc.
configure_file(${hostile}/fifo_buffer.gltf ${edges}/fifo_buffer.gltf COPYONLY)
if(NOT EXISTS ${edges}/fifo_buffer.bin)
    execute_process(COMMAND mkfifo ${edges}/fifo_buffer.bin)
endif()
zahir_cli_test(edges_fifo_buffer ARGS info ${edges}/fifo_buffer.gltf CODE 2 STDERR "fifo_buffer.bin : is not a regular file")
zahir_cli_test(edges_dot_buffer ARGS info ${hostile}/dot_buffer.gltf CODE 2 STDERR "dot_buffer.gltf: .* is a directory")

# 4. An element of no properties claiming 2^63 - 1 items looped 9.2e18 times.
zahir_cli_test(edges_ply_junk ARGS info ${hostile}/junk_element.ply CODE 2
    STDERR "junk_element.ply:3: element 'junk' has 9223372036854775807 items, larger than the file")

# 8. A texture with a 5,000-character name, or a symbolic-link loop: exit 1 "internal error: filesystem error".
string(REPEAT "t" 5000 long_name)
set(spot ${ZAHIR_BUNDLED_DATA_DIR}/spot/spot_triangulated.obj)
zahir_cli_test(edges_texture_long_name ARGS render ${spot} -o ${edges}/x.png --style textured
    --texture ${edges}/${long_name}.png CODE 2 STDERR "file name too long")
file(CREATE_LINK loop.png ${edges}/loop.png SYMBOLIC)
zahir_cli_test(edges_texture_loop ARGS render ${spot} -o ${edges}/x.png --style textured --texture ${edges}/loop.png
    CODE 2 STDERR "loop.png: is a symbolic link loop")

# 10. Latin-1 bytes in MD2 frame and skin names and in an OBJ usemtl name went raw into the JSON: now U+FFFD.
zahir_cli_test(edges_md2_latin1 ARGS info ${hostile}/latin1_names.md2 CODE 0
    JSON "frame_names.2=r�n1;skins.0=models/test/s�in.pcx")
zahir_cli_test(edges_obj_latin1 ARGS info ${hostile}/latin1_usemtl.obj CODE 0 JSON "materials.0=caf�")

set_tests_properties(cli.edges_deep_json cli.edges_fifo_buffer cli.edges_dot_buffer cli.edges_ply_junk
    cli.edges_texture_long_name cli.edges_texture_loop cli.edges_md2_latin1 cli.edges_obj_latin1
    PROPERTIES TIMEOUT 60)
