# cmake -DIN=<io/dds/idl/T.idl> -DTYPE=<T> -DOUT=<dir/T.idl> -P ros2_dds_idl.cmake
#
# Derives, at build time, the IDL that a ROS 2 interface package's DDS layer uses from auvgrav's own IDL:
# struct auvgrav_msgs::msg::T becomes auvgrav_msgs::msg::dds_::T_ (the ROS 2 type-name mapping, as
# rosidl_generator_dds_idl writes it and as `fastddsgen -typeros2` registers it). Nothing else changes:
# members, their order, types and the @final annotation are copied verbatim. Why it is needed: idlc takes
# the type name from the IDL scope, so idlc on io/dds/idl/T.idl as it is registers
# "auvgrav_msgs::msg::T", which no ROS 2 node and no auvgrav process would match.
# Any file that is not of the expected shape (one `module msg {`, one `struct T {`) is an error naming it.
foreach(v IN ITEMS IN TYPE OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "ros2_dds_idl.cmake: -D${v}=... is required")
  endif()
endforeach()
file(READ "${IN}" idl)

string(REGEX MATCHALL "module[ \t\r\n]+msg[ \t\r\n]*\\{" msg_modules "${idl}")
list(LENGTH msg_modules n_msg)
string(REGEX MATCHALL "struct[ \t\r\n]+[A-Za-z_][A-Za-z0-9_]*[ \t\r\n]*\\{" structs "${idl}")
list(LENGTH structs n_structs)
string(REGEX MATCHALL "struct[ \t\r\n]+${TYPE}[ \t\r\n]*\\{" wanted "${idl}")
list(LENGTH wanted n_wanted)
if(NOT n_msg EQUAL 1 OR NOT n_structs EQUAL 1 OR NOT n_wanted EQUAL 1)
  message(FATAL_ERROR "${IN}: expected exactly one `module msg {` (found ${n_msg}) and exactly one struct, "
                      "named ${TYPE} (found ${n_structs} struct(s), ${n_wanted} named ${TYPE}); "
                      "cannot derive the ROS 2 DDS IDL")
endif()

string(REGEX REPLACE "module[ \t\r\n]+msg[ \t\r\n]*\\{" "module msg { module dds_ {" idl "${idl}")
string(REGEX REPLACE "struct[ \t\r\n]+${TYPE}[ \t\r\n]*\\{" "struct ${TYPE}_ {" idl "${idl}")
# Braces close positionally: one more `};` at the end closes the added module dds_.
set(idl "// Generated at build time by tests/dds_interop/ros2_dds_idl.cmake from ${IN}: do not edit.\n${idl}};  // module dds_ (added)\n")

# Write only when changed, so an unchanged IDL does not trigger a rebuild.
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
  if(old STREQUAL idl)
    return()
  endif()
endif()
file(WRITE "${OUT}" "${idl}")
