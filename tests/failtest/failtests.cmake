# Misuse that must not compile (Eigen's failtest idea). Each file is built twice: as is, where the build must
# fail with a message naming the unmet concept, and with ZAHIR_FAILTEST_CONTROL, where it must succeed, so a
# typo cannot pass for a concept failure. Both stop after semantic analysis (-fsyntax-only: templates are
# instantiated and static_asserts fire, no code is generated), which is all either needs and halves their
# time; object libraries, so there is no link.
function(zahir_failtest name regex)
    add_library(failtest_${name} OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/failtest/${name}.cpp)
    target_link_libraries(failtest_${name} PRIVATE zahir::zahir)
    add_library(failtest_${name}_control OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/failtest/${name}.cpp)
    target_link_libraries(failtest_${name}_control PRIVATE zahir::zahir)
    target_compile_options(failtest_${name} PRIVATE -fsyntax-only)
    target_compile_options(failtest_${name}_control PRIVATE -fsyntax-only)
    target_compile_definitions(failtest_${name}_control PRIVATE ZAHIR_FAILTEST_CONTROL)

    add_test(NAME failtest.${name}
        COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target failtest_${name})
    set_tests_properties(failtest.${name} PROPERTIES LABELS failtest PASS_REGULAR_EXPRESSION "${regex}")
    add_test(NAME failtest.${name}_control
        COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target failtest_${name}_control)
    set_tests_properties(failtest.${name}_control PROPERTIES LABELS failtest)
    # Two builds in one tree must not run at once.
    set_tests_properties(failtest.${name} failtest.${name}_control PROPERTIES RESOURCE_LOCK zahir_build_tree)
endfunction()

zahir_failtest(not_a_surface "required for the satisfaction of 'Surface<S>'|constraints not satisfied.*Surface")
zahir_failtest(not_topological "TopologicalSurface")
zahir_failtest(not_a_shading_model "ShadingModel: the shading type has no .static std::string glsl")
zahir_failtest(handle_kinds "no matching function|cannot convert|could not convert")
zahir_failtest(contour_function_typo "ContourFunction: the function type has no member .void values")
zahir_failtest(feature_size_required "no matching function for call to .*SuggestiveLine|no matching constructor")
zahir_failtest(crossing_no_call "ZeroCrossing: the crossing type has no .float operator")
zahir_failtest(visibility_no_apply "VisibilityPolicy: the visibility type has no member .void apply")
zahir_failtest(segment_family_return "SegmentFamily: .lines.const S&, const ViewTerms&. const. must return")
zahir_failtest(image_filter_hook "ImageFilter: the optional hook .set_uniforms. must be callable as")
zahir_failtest(render_pass_no_run "RenderPass: a pass type of this Pipeline has no member .void run")
zahir_failtest(frame_family_no_value_at "FrameFunction: the family type has no member .float value_at")
