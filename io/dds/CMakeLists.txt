# auvgrav_dds_types — the DDS types of io/, generated at build time by fastddsgen 2.3.0 from idl/*.idl
# (-typeros2: registered names auvgrav_msgs::msg::dds_::X_, as a ROS 2 node expects). Generated code
# is not ours: no auvgrav_warnings here, and its headers are SYSTEM includes for the consumers.
# Only io/dds/src/dds.cpp and io/recording/src/recording.cpp use it (PRIVATE dependency of auvgrav::io); the
# private header convert.hpp (plain struct <-> generated type) is in this folder.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(AUVGRAV_DDS_TYPES TriaxSample NavSolution GravityOutput EngineStatus SourceStatus)
set(AUVGRAV_DDS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_srcs "")
set(previous "")
foreach(type ${AUVGRAV_DDS_TYPES})
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/idl/${type}.idl)
  set(outs
    ${AUVGRAV_DDS_GEN_DIR}/${type}.cxx ${AUVGRAV_DDS_GEN_DIR}/${type}PubSubTypes.cxx
    ${AUVGRAV_DDS_GEN_DIR}/${type}.h ${AUVGRAV_DDS_GEN_DIR}/${type}PubSubTypes.h)
  add_custom_command(OUTPUT ${outs}
    # fastddsgen refuses to write into a folder that does not exist yet.
    COMMAND ${CMAKE_COMMAND} -E make_directory ${AUVGRAV_DDS_GEN_DIR}
    COMMAND ${FASTDDSGEN} -replace -typeros2 -d ${AUVGRAV_DDS_GEN_DIR} ${idl}
    # One fastddsgen at a time (each waits for the previous type's files): a fresh -j 2 build once
    # compiled EngineStatusPubSubTypes.cxx before it was complete while two generators ran side by side.
    DEPENDS ${idl} ${previous}
    COMMENT "fastddsgen ${type}.idl"
    VERBATIM)
  set(previous ${outs})
  list(APPEND gen_srcs ${AUVGRAV_DDS_GEN_DIR}/${type}.cxx ${AUVGRAV_DDS_GEN_DIR}/${type}PubSubTypes.cxx)
  list(APPEND gen_hdrs ${AUVGRAV_DDS_GEN_DIR}/${type}.h ${AUVGRAV_DDS_GEN_DIR}/${type}PubSubTypes.h)
endforeach()

# The headers are sources too: the Ninja generator then makes every target that links this one wait for
# them before compiling (io/recording and io/dds include them; a clean -j 2 build raced without this).
add_library(auvgrav_dds_types STATIC ${gen_srcs} ${gen_hdrs})
target_include_directories(auvgrav_dds_types SYSTEM PUBLIC $<BUILD_INTERFACE:${AUVGRAV_DDS_GEN_DIR}>)
target_include_directories(auvgrav_dds_types PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(auvgrav_dds_types PUBLIC fastrtps fastcdr)
set_target_properties(auvgrav_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME dds_types)
# auvgrav_io links it PRIVATE, but a static library's private dependencies are part of its export.
install(TARGETS auvgrav_dds_types EXPORT auvgravTargets ARCHIVE DESTINATION lib)
