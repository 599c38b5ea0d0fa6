// CDR decoding of io/'s DDS types (fastddsgen 2.3 code on Fast CDR 1.0) from arbitrary bytes: the first
// byte picks the type, the rest is the serialized payload (4-byte encapsulation + CDR body), as a DDS peer
// or a recording would deliver it. Checks, per type:
//   - the type auvgrav registers (dds_convert::Checked<generated PubSubType>), whose deserialize Fast DDS
//     calls inside DataReader::take_next_sample, and io's dds_convert::deserialize (recordings) neither
//     crash nor let an exception escape (the generated PubSubType alone let fastcdr's BadParamException
//     out: regress-cdr-bad-encapsulation-*.bin);
//   - both agree on whether the payload decodes;
//   - a decoded message re-encodes to bytes that decode to the same message (compared by re-encoding).

#include "EngineStatusPubSubTypes.h"
#include "GravityOutputPubSubTypes.h"
#include "NavSolutionPubSubTypes.h"
#include "SourceStatusPubSubTypes.h"
#include "TriaxSamplePubSubTypes.h"
#include "convert.hpp"
#include "fuzz_support.hpp"

#include <exception>
#include <string>
#include <typeinfo>

namespace conv = auvgrav::io::dds_convert;
namespace msg = auvgrav_msgs::msg;

namespace {

template <class PubSubType, class Msg>
void check_type(const std::uint8_t* data, std::size_t size) {
  conv::Checked<PubSubType> type;
  const std::string name = type.getName();
  bool direct = false;
  Msg m1;
  {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
    if (size) std::memcpy(payload.data, data, size);
    payload.length = static_cast<std::uint32_t>(size);
    try {
      direct = type.deserialize(&payload, &m1);
    } catch (const std::exception& e) {
      fuzz::fail(name + ": PubSubType::deserialize threw " + typeid(e).name() + " (" + e.what() +
                 "): inside DataReader::take_next_sample this escapes from Fast DDS into the reader");
    }
  }
  Msg m2;
  const bool wrapped = conv::deserialize<PubSubType>(data, size, m2);
  if (size >= 4) fuzz::check(direct == wrapped, name + ": dds_convert::deserialize and the PubSubType disagree");
  if (!wrapped) return;
  const auto bytes = conv::serialize<PubSubType>(m2);
  Msg m3;
  fuzz::check(conv::deserialize<PubSubType>(bytes.data(), bytes.size(), m3), name + ": a re-encoded message does not decode");
  fuzz::check(conv::serialize<PubSubType>(m3) == bytes, name + ": decode → encode → decode → encode differs");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 4096) return 0;
  const std::uint8_t which = data[0] % 5;
  ++data;
  --size;
  switch (which) {
    case 0: check_type<msg::TriaxSamplePubSubType, msg::TriaxSample>(data, size); break;
    case 1: check_type<msg::NavSolutionPubSubType, msg::NavSolution>(data, size); break;
    case 2: check_type<msg::GravityOutputPubSubType, msg::GravityOutput>(data, size); break;
    case 3: check_type<msg::EngineStatusPubSubType, msg::EngineStatus>(data, size); break;
    default: check_type<msg::SourceStatusPubSubType, msg::SourceStatus>(data, size); break;
  }
  return 0;
}
