# Interoperability (issue #5): another DDS implementation, and the ROS 2 .msg files, against io/dds/.
#
# dds_interop_ros2_msg_test (label unit): parses io/dds/msg/*.msg and io/dds/idl/*.idl and checks them field by
#   field (name, order, ROS 2 → IDL type mapping). Needs nothing but the two folders.
# dds_interop_cyclone_test (label dds): Eclipse Cyclone DDS (auvgrav_cyclone_peer, C, idlc types) against
#   `auvgrav live` over UDP loopback. Cyclone DDS is a test-only dependency (cyclonedds-dev for the library,
#   cyclonedds-tools for idlc; tools/install-deps.sh installs both). With AUVGRAV_INTEROP_TESTS=ON (the
#   default) and Cyclone missing, the test is still registered and fails, saying why: never silently skipped.

auvgrav_add_test(dds_interop_ros2_msg_test SOURCES ros2_msg_test.cpp LABELS unit)
target_compile_definitions(dds_interop_ros2_msg_test PRIVATE
  AUVGRAV_MSG_DIR="${PROJECT_SOURCE_DIR}/io/dds/msg" AUVGRAV_IDL_DIR="${PROJECT_SOURCE_DIR}/io/dds/idl")

option(AUVGRAV_INTEROP_TESTS "Build the Cyclone DDS interoperability test (needs cyclonedds-dev, cyclonedds-tools)" ON)
if(NOT AUVGRAV_INTEROP_TESTS)
  message(STATUS "auvgrav: AUVGRAV_INTEROP_TESTS=OFF: the Cyclone DDS interoperability test is not built")
  return()
endif()

find_package(CycloneDDS QUIET CONFIG)
find_program(AUVGRAV_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT AUVGRAV_IDLC)
  set(lib "no")
  if(CycloneDDS_FOUND)
    set(lib "yes")
  endif()
  set(why "Cyclone DDS not found (CycloneDDS CMake package: ${lib}; idlc: ${AUVGRAV_IDLC}): \
install cyclonedds-dev and cyclonedds-tools (tools/install-deps.sh does), or configure with \
-DAUVGRAV_INTEROP_TESTS=OFF to leave the interoperability test out")
  message(WARNING "auvgrav: ${why}. The test dds_interop_cyclone_test is registered and will FAIL.")
  # Prints why, and fails (FAIL_REGULAR_EXPRESSION: `cmake -E echo` itself exits 0).
  add_test(NAME dds_interop_cyclone_test COMMAND ${CMAKE_COMMAND} -E echo "dds_interop_cyclone_test: ${why}")
  set_tests_properties(dds_interop_cyclone_test PROPERTIES LABELS dds FAIL_REGULAR_EXPRESSION "Cyclone DDS not found")
  return()
endif()
message(STATUS "auvgrav: Cyclone DDS ${CycloneDDS_VERSION} found: building the interoperability test")

# The generated code is C (designated initialisers, compound literals).
enable_language(C)

# idlc on io/dds/idl/T.idl as it is would register "auvgrav_msgs::msg::T"; a ROS 2 node and auvgrav
# (fastddsgen -typeros2) use "auvgrav_msgs::msg::dds_::T_". ros2_dds_idl.cmake derives that IDL at build
# time (module dds_, struct T_; members copied verbatim), so the types cannot drift from io/dds/idl/.
set(gen ${CMAKE_CURRENT_BINARY_DIR}/ros2_idl)
set(gen_srcs "")
foreach(type TriaxSample NavSolution GravityOutput EngineStatus SourceStatus)
  set(src_idl ${PROJECT_SOURCE_DIR}/io/dds/idl/${type}.idl)
  add_custom_command(OUTPUT ${gen}/${type}.idl
    COMMAND ${CMAKE_COMMAND} -DIN=${src_idl} -DTYPE=${type} -DOUT=${gen}/${type}.idl
            -P ${CMAKE_CURRENT_SOURCE_DIR}/ros2_dds_idl.cmake
    DEPENDS ${src_idl} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_dds_idl.cmake
    COMMENT "ROS 2 DDS IDL for ${type}"
    VERBATIM)
  add_custom_command(OUTPUT ${gen}/${type}.c ${gen}/${type}.h
    COMMAND ${AUVGRAV_IDLC} -o ${gen} ${gen}/${type}.idl
    DEPENDS ${gen}/${type}.idl
    COMMENT "idlc ${type}.idl"
    VERBATIM)
  list(APPEND gen_srcs ${gen}/${type}.c)
endforeach()

# Generated code is not ours: no warnings flags for it.
add_library(auvgrav_cyclone_types STATIC ${gen_srcs})
target_include_directories(auvgrav_cyclone_types SYSTEM PUBLIC ${gen})
target_link_libraries(auvgrav_cyclone_types PUBLIC CycloneDDS::ddsc)
set_target_properties(auvgrav_cyclone_types PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)

add_executable(auvgrav_cyclone_peer cyclone_peer.c)
target_link_libraries(auvgrav_cyclone_peer PRIVATE auvgrav_cyclone_types)
set_target_properties(auvgrav_cyclone_peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_definitions(auvgrav_cyclone_peer PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(auvgrav_cyclone_peer PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(AUVGRAV_WERROR)
  target_compile_options(auvgrav_cyclone_peer PRIVATE -Werror)
endif()

auvgrav_add_test(dds_interop_cyclone_test SOURCES cyclone_interop_test.cpp
  LIBS auvgrav::io auvgrav::scenarios auvgrav_test_cli LABELS dds TIMEOUT 300)
target_compile_definitions(dds_interop_cyclone_test PRIVATE AUVGRAV_CYCLONE_PEER="$<TARGET_FILE:auvgrav_cyclone_peer>")
add_dependencies(dds_interop_cyclone_test auvgrav_cyclone_peer)
auvgrav_sanitizer_test_environment()  # sanitizer builds: ASan/LSan/UBSan options of these tests
