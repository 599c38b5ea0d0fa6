#pragma once
// ROS 2 type descriptions and their RIHS01 type hashes (REP 2011, "ROS Interface Hashing Standard",
// version 01), as rosbag2 stores them in a recording (topics.type_description_hash,
// message_definitions.type_description_hash, metadata.yaml) and as rmw announces them.
//
// A type description is the type's name ("pkg/msg/Name") and its fields in order, each with a type id
// (type_description_interfaces/msg/FieldType), a capacity (fixed array size, bounded sequence bound), a string capacity
// (bounded strings only) and, for a nested type, its name. Constants and default values are not part of
// the hash. The hash is "RIHS01_" + the SHA-256, in lower-case hex, of the JSON text
//   {"type_description": T, "referenced_type_descriptions": [R...]}
// with T = {"type_name": ..., "fields": [{"name": ..., "type": {"type_id": N, "capacity": N,
// "string_capacity": N, "nested_type_name": ...}}, ...]}, the referenced types (every nested type,
// transitively) sorted by name, keys in that order, ", " and ": " as separators, no other spaces.
//
// The .msg parser takes the forms of the ROS 2 interface definition ("About ROS 2 interfaces"): the
// primitive types (bool byte char float32 float64 int8..uint64 string wstring), `string<=N`, `T[N]`,
// `T[]`, `T[<=N]`, nested types `pkg/Name` or `Name` (same package), constants `TYPE NAME=VALUE`
// (skipped), default values after the name (ignored), `#` comments.
// Tested against published hashes in tests/io/ros2_type_hash_test.cpp.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace auvgrav::io {

struct Ros2FieldType {
  int type_id = 0;             ///< FieldType constant, e.g. 8 int64, 17 string, 56 int64 array
  std::uint64_t capacity = 0;  ///< fixed array size or bounded sequence bound (0 otherwise)
  std::uint64_t string_capacity = 0;  ///< bound of a bounded string (0 otherwise)
  std::string nested_type_name;       ///< "pkg/msg/Name" for a nested type ("" otherwise)
};

struct Ros2Field {
  std::string name;
  Ros2FieldType type;
};

struct Ros2TypeDescription {
  std::string type_name;  ///< "pkg/msg/Name"
  std::vector<Ros2Field> fields;
};

/// Parses a .msg text of type `type_name` ("pkg/msg/Name"; the package resolves unqualified nested
/// types). @throws std::invalid_argument "type_name:line: reason" on a line it cannot read.
Ros2TypeDescription parse_ros2_msg(std::string_view msg_text, const std::string& type_name);

/// The RIHS01 hash of `top`; `known` holds the descriptions of every type it nests (transitively; extra
/// ones are ignored). @throws std::invalid_argument when a nested type is not in `known`.
std::string rihs01_type_hash(const Ros2TypeDescription& top, const std::vector<Ros2TypeDescription>& known = {});

/// The JSON text that is hashed (for tests and for readers that want to check it).
std::string rihs01_hashable_json(const Ros2TypeDescription& top, const std::vector<Ros2TypeDescription>& known = {});

}  // namespace auvgrav::io
