// RIHS01 type hashes (io/recording/ros2_type_hash.hpp) against hashes published by ROS 2's own generator
// (rosidl_generator_type_description, in the rosidl_generator_c output `*__description.c` of public
// packages built with ROS 2 Iron/Jazzy):
//  - builtin_interfaces/msg/Time: RIHS01_b106235e...c197, the EXPECTED_HASH every package that nests Time
//    carries (e.g. mocap4r2_control_msgs' control__description.c, gpd_ros' grasp_config_list__description.c);
//  - mocap4r2_control_msgs/msg/Control (int8 constants, a nested Time, strings, string[]): RIHS01_21a44c9c...;
//  - my_robot_interfaces/msg/LedPanelState (int64[3]): RIHS01_ef97d1e8...;
//  - clearpath_platform_msgs/msg/DisplayStatus (two string<=49): RIHS01_4a205464...;
//  - shape_msgs/msg/SolidPrimitive (float64[<=3], constants, a nested Polygon that nests Point32[]):
//    RIHS01_2802a151..., with geometry_msgs/msg/Polygon RIHS01_3782f9f0... and Point32 RIHS01_2fc4db7c...
//    (its solid_primitive__description.c).
// The .msg texts are those generated files' toplevel_type_raw_source (Time's from builtin_interfaces).
#include "auvgrav/io/recording/ros2_type_hash.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace auvgrav::io {
namespace {

const char* kTimeMsg =
    "# This message communicates ROS Time defined here:\n"
    "# https://design.ros2.org/articles/clock_and_time.html\n"
    "\n"
    "# The seconds component, valid over all int32 values.\n"
    "int32 sec\n"
    "\n"
    "# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.\n"
    "uint32 nanosec\n";

TEST(Rihs01, BuiltinInterfacesTimeMatchesThePublishedHash) {
  const auto d = parse_ros2_msg(kTimeMsg, "builtin_interfaces/msg/Time");
  ASSERT_EQ(d.fields.size(), 2u);
  EXPECT_EQ(rihs01_type_hash(d), "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197");
  EXPECT_EQ(rihs01_hashable_json(d),
            "{\"type_description\": {\"type_name\": \"builtin_interfaces/msg/Time\", \"fields\": [{\"name\": \"sec\", "
            "\"type\": {\"type_id\": 6, \"capacity\": 0, \"string_capacity\": 0, \"nested_type_name\": \"\"}}, "
            "{\"name\": \"nanosec\", \"type\": {\"type_id\": 7, \"capacity\": 0, \"string_capacity\": 0, "
            "\"nested_type_name\": \"\"}}]}, \"referenced_type_descriptions\": []}");
}

TEST(Rihs01, NestedTypeConstantsAndStringSequenceMatchThePublishedHash) {
  const auto time = parse_ros2_msg(kTimeMsg, "builtin_interfaces/msg/Time");
  const auto control = parse_ros2_msg(
      "int8 START=0\nint8 ACK_START=1\nint8 STOP=2\nint8 ACK_STOP=3\n\nint8 control_type\n"
      "builtin_interfaces/Time stamp\n\nstring mocap4r2_source\nstring session_id\nstring[] mocap4r2_systems",
      "mocap4r2_control_msgs/msg/Control");
  ASSERT_EQ(control.fields.size(), 5u);  // the four constants are not fields
  EXPECT_EQ(control.fields[1].type.nested_type_name, "builtin_interfaces/msg/Time");
  EXPECT_EQ(rihs01_type_hash(control, {time}),
            "RIHS01_21a44c9c2e2cba55e8dca402e94da6fd36986b4e98056576354be9d4ff0c7cfa");
  EXPECT_THROW(rihs01_type_hash(control), std::invalid_argument);  // Time's description missing
}

TEST(Rihs01, FixedArrayMatchesThePublishedHash) {
  const auto d = parse_ros2_msg("int64[3] led_states", "my_robot_interfaces/msg/LedPanelState");
  EXPECT_EQ(d.fields.at(0).type.type_id, 56);
  EXPECT_EQ(d.fields.at(0).type.capacity, 3u);
  EXPECT_EQ(rihs01_type_hash(d), "RIHS01_ef97d1e89b9ec6c2798f5b8b96e96af4feb67ab29e4b2135fa621a27af356ba9");
  // One element more is another type.
  EXPECT_NE(rihs01_type_hash(parse_ros2_msg("int64[4] led_states", "my_robot_interfaces/msg/LedPanelState")),
            rihs01_type_hash(d));
}

TEST(Rihs01, BoundedStringsMatchThePublishedHash) {
  const auto d = parse_ros2_msg(
      "# This message is used to set the two lines of text on the bottom of the e-ink display\n"
      "string<=49 string1\nstring<=49 string2",
      "clearpath_platform_msgs/msg/DisplayStatus");
  EXPECT_EQ(d.fields.at(0).type.type_id, 21);
  EXPECT_EQ(d.fields.at(0).type.string_capacity, 49u);
  EXPECT_EQ(rihs01_type_hash(d), "RIHS01_4a205464855a8ae6d54577c142706cca3f5e71313dea5541eee5f3b83339d1c5");
}

TEST(Rihs01, BoundedSequenceAndTransitiveNestedTypesMatchThePublishedHashes) {
  const auto point32 = parse_ros2_msg("float32 x\nfloat32 y\nfloat32 z", "geometry_msgs/msg/Point32");
  const auto polygon = parse_ros2_msg("# A specification of a polygon\nPoint32[] points", "geometry_msgs/msg/Polygon");
  EXPECT_EQ(polygon.fields.at(0).type.type_id, 145);
  EXPECT_EQ(polygon.fields.at(0).type.nested_type_name, "geometry_msgs/msg/Point32");
  const auto solid = parse_ros2_msg(
      "uint8 BOX=1\nuint8 SPHERE=2\n\n# The type of the shape\nuint8 type\n\n"
      "float64[<=3] dimensions  # At no point will dimensions have a length > 3.\n\nuint8 BOX_X=0\n"
      "uint8 PRISM_HEIGHT=0\ngeometry_msgs/Polygon polygon",
      "shape_msgs/msg/SolidPrimitive");
  ASSERT_EQ(solid.fields.size(), 3u);
  EXPECT_EQ(solid.fields[1].type.type_id, 107);
  EXPECT_EQ(solid.fields[1].type.capacity, 3u);
  EXPECT_EQ(rihs01_type_hash(point32), "RIHS01_2fc4db7cae16a4582c79a56b66173a8d48d52c7dc520ddc55a0d4bcf2a4bfdbc");
  EXPECT_EQ(rihs01_type_hash(polygon, {point32}),
            "RIHS01_3782f9f0bf044964d692d6c017d705e37611afb1f0bf6a9dee248a7dda0f784a");
  // Polygon is given, Point32 reached through it; the order given does not matter (sorted by name).
  EXPECT_EQ(rihs01_type_hash(solid, {polygon, point32}),
            "RIHS01_2802a15190aadc3f496584df4b0b4c5824d8a0b31aaef839faa75bc34dda38ac");
  EXPECT_EQ(rihs01_type_hash(solid, {point32, polygon}), rihs01_type_hash(solid, {polygon, point32}));
  EXPECT_THROW(rihs01_type_hash(solid, {polygon}), std::invalid_argument);  // Point32 missing
}

TEST(Rihs01, DefaultValuesAndCommentsDoNotChangeTheHash) {
  const auto plain = parse_ros2_msg("int32 sec\nuint32 nanosec", "builtin_interfaces/msg/Time");
  const auto with_defaults = parse_ros2_msg("int32 sec 5   # five\nuint32 nanosec 7", "builtin_interfaces/msg/Time");
  EXPECT_EQ(rihs01_type_hash(plain), rihs01_type_hash(with_defaults));
  EXPECT_EQ(rihs01_type_hash(plain), "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197");
}

TEST(Rihs01, BadLinesAreRefusedWithTheirLine) {
  try {
    parse_ros2_msg("int32 sec\nint32\n", "pkg/msg/T");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pkg/msg/T:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_ros2_msg("float64<=3 x", "pkg/msg/T"), std::invalid_argument);
  EXPECT_THROW(parse_ros2_msg("int64[0] x", "pkg/msg/T"), std::invalid_argument);
  EXPECT_THROW(parse_ros2_msg("int64 x-y", "pkg/msg/T"), std::invalid_argument);
  EXPECT_THROW(parse_ros2_msg("# only a comment\n", "pkg/msg/T"), std::invalid_argument);
}

}  // namespace
}  // namespace auvgrav::io
