#pragma once
// TEST ONLY: fault injection for the loss tests (tests/dds_cli/live_loss_test.cpp), through Fast DDS's own
// fault-injecting shim transport (eprosima::fastdds::rtps::test_UDPv4TransportDescriptor, exported by
// Debian's libfastrtps 2.9). Off unless the environment variable AUVGRAV_TEST_DDS_FAULTS is set; never
// set it on a vehicle. Its value is a comma-separated list of
//   drop=P            drop P % of every RTPS message this participant sends (0..100; discovery included)
//   lease_s=S         participant lease duration S seconds (announcements every S/4): a partition longer
//                     than S makes the peers forget each other, as the 20-s default does in the field
//   partition_file=F  drop every message this participant sends while the file F exists (checked every
//                     10 ms). Both sides of a link given the same F make a two-way partition that the
//                     test starts and ends by creating and removing F.
// With drop or partition_file the participant's transport becomes that shim over UDPv4 (127.0.0.1 only
// with transport udp-loopback), replacing the configured one (shared memory cannot drop); lease_s alone
// keeps the configured transport (the network-namespace test uses it with a real link going down).

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace auvgrav::io::detail {

/// Applies AUVGRAV_TEST_DDS_FAULTS to qos (nothing when the variable is unset or empty).
/// @throws std::invalid_argument naming the variable and the item it does not understand.
void apply_test_faults(eprosima::fastdds::dds::DomainParticipantQos& qos, bool loopback_only);

}  // namespace auvgrav::io::detail
