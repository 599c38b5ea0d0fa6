# Embedding examples: built with the project and run by ctest, so they cannot rot.
add_executable(auvgrav_embed_example embed_onboard.cpp)
target_link_libraries(auvgrav_embed_example PRIVATE auvgrav::io)
auvgrav_warnings(auvgrav_embed_example)
if(BUILD_TESTING)
  # --self-test publishes 2000 triax + 1000 nav samples to the embedded node and fails unless all arrive.
  set(out ${CMAKE_BINARY_DIR}/example-out/embed_onboard)
  add_test(NAME example_embed_onboard
           COMMAND sh -c "rm -rf '${out}' && exec '$<TARGET_FILE:auvgrav_embed_example>' --self-test --seconds 60 --out '${out}'")
  set_tests_properties(example_embed_onboard PROPERTIES LABELS dds TIMEOUT 120)
endif()
auvgrav_sanitizer_test_environment()  # sanitizer builds: ASan/LSan/UBSan options of these tests
