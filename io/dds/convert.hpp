#pragma once
/// @file convert.hpp  (private to io/: dds.cpp, recording.cpp)
/// Plain structs <-> fastddsgen types, field by field, and the CDR payload (with its 4-byte
/// encapsulation header, as on the wire and as rosbag2 stores it) through the generated PubSubTypes.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "EngineStatus.h"
#include "EngineStatusPubSubTypes.h"
#include "SourceStatus.h"
#include "SourceStatusPubSubTypes.h"
#include "GravityOutput.h"
#include "GravityOutputPubSubTypes.h"
#include "NavSolution.h"
#include "NavSolutionPubSubTypes.h"
#include "TriaxSample.h"
#include "TriaxSamplePubSubTypes.h"
#include "auvgrav/engine/track.hpp"
#include "auvgrav/io/dds/dds.hpp"
#include "auvgrav/models/samples.hpp"

namespace auvgrav::io::dds_convert {

namespace msg = auvgrav_msgs::msg;

inline msg::TriaxSample to_msg(const TriaxSample& s) {
  msg::TriaxSample m;
  m.t_ns(s.t_ns);
  m.ax_mps2(s.ax_mps2);
  m.ay_mps2(s.ay_mps2);
  m.az_mps2(s.az_mps2);
  m.v_mps2(s.v_mps2);
  m.temp_degc(s.temp_degC);
  m.seq(s.seq);
  m.status(s.status);
  return m;
}

inline TriaxSample from_msg(const msg::TriaxSample& m) {
  TriaxSample s;
  s.t_ns = m.t_ns();
  s.ax_mps2 = m.ax_mps2();
  s.ay_mps2 = m.ay_mps2();
  s.az_mps2 = m.az_mps2();
  s.v_mps2 = m.v_mps2();
  s.temp_degC = m.temp_degc();
  s.seq = m.seq();
  s.status = m.status();
  return s;
}

inline msg::NavSolution to_msg(const NavSample& s) {
  msg::NavSolution m;
  m.t_ns(s.t_ns);
  m.lat_deg(s.lat_deg);
  m.lon_deg(s.lon_deg);
  m.depth_m(s.depth_m);
  m.v_east_mps(s.v_east_mps);
  m.v_north_mps(s.v_north_mps);
  m.v_up_mps(s.v_up_mps);
  m.heading_deg(s.heading_deg);
  m.pitch_deg(s.pitch_deg);
  m.roll_deg(s.roll_deg);
  m.quality(s.quality);
  return m;
}

inline NavSample from_msg(const msg::NavSolution& m) {
  NavSample s;
  s.t_ns = m.t_ns();
  s.lat_deg = m.lat_deg();
  s.lon_deg = m.lon_deg();
  s.depth_m = m.depth_m();
  s.v_east_mps = m.v_east_mps();
  s.v_north_mps = m.v_north_mps();
  s.v_up_mps = m.v_up_mps();
  s.heading_deg = m.heading_deg();
  s.pitch_deg = m.pitch_deg();
  s.roll_deg = m.roll_deg();
  s.quality = m.quality();
  return s;
}

inline msg::GravityOutput to_msg(const engine::TrackPoint& p) {
  msg::GravityOutput m;
  m.t_ns(p.t_ns);
  m.lat_deg(p.lat_deg);
  m.lon_deg(p.lon_deg);
  m.depth_m(p.depth_m);
  m.line_id(static_cast<std::int32_t>(p.line_id));
  m.heading_deg(p.heading_deg);
  m.speed_mps(p.speed_mps);
  m.g_obs_mps2(p.g_obs_mps2);
  m.kinematic_mps2(p.kinematic_mps2);
  m.eotvos_mps2(p.eotvos_mps2);
  m.gamma_surface_mps2(p.gamma_surface_mps2);
  m.free_water_mps2(p.free_water_mps2);
  m.tide_mps2(p.tide_mps2);
  m.drift_mps2(p.drift_mps2);
  m.thermal_mps2(p.thermal_mps2);
  m.anomaly_mps2(p.anomaly_mps2);
  m.sigma_mps2(p.sigma_mps2);
  m.half_wavelength_m(p.half_wavelength_m);
  m.flags(p.flags);
  return m;
}

inline engine::TrackPoint from_msg(const msg::GravityOutput& m) {
  engine::TrackPoint p;
  p.t_ns = m.t_ns();
  p.lat_deg = m.lat_deg();
  p.lon_deg = m.lon_deg();
  p.depth_m = m.depth_m();
  p.line_id = m.line_id();
  p.heading_deg = m.heading_deg();
  p.speed_mps = m.speed_mps();
  p.g_obs_mps2 = m.g_obs_mps2();
  p.kinematic_mps2 = m.kinematic_mps2();
  p.eotvos_mps2 = m.eotvos_mps2();
  p.gamma_surface_mps2 = m.gamma_surface_mps2();
  p.free_water_mps2 = m.free_water_mps2();
  p.tide_mps2 = m.tide_mps2();
  p.drift_mps2 = m.drift_mps2();
  p.thermal_mps2 = m.thermal_mps2();
  p.anomaly_mps2 = m.anomaly_mps2();
  p.sigma_mps2 = m.sigma_mps2();
  p.half_wavelength_m = m.half_wavelength_m();
  p.flags = m.flags();
  return p;
}

inline msg::EngineStatus to_msg(const EngineStatusMsg& s) {
  msg::EngineStatus m;
  m.t_ns(s.t_ns);
  m.triax_in(s.triax_in);
  m.triax_used(s.triax_used);
  m.nav_in(s.nav_in);
  m.nav_used(s.nav_used);
  std::copy(s.rejected.begin(), s.rejected.end(), m.rejected().begin());
  m.triax_gaps(s.triax_gaps);
  m.nav_gaps(s.nav_gaps);
  m.outputs(s.outputs);
  m.outputs_flagged(s.outputs_flagged);
  m.lag_s(s.lag_s);
  m.health(s.health.substr(0, kHealthMaxLength));
  m.drift_b0_mps2(s.drift_b0_mps2);
  m.drift_b1_mps2_per_day(s.drift_b1_mps2_per_day);
  m.thermal_c_mps2_per_k(s.thermal_c_mps2_per_K);
  m.thermal_d_mps2_per_kps(s.thermal_d_mps2_per_Kps);
  m.triax_publishers(s.triax_publishers);
  m.nav_publishers(s.nav_publishers);
  m.triax_lost(s.triax_lost);
  m.nav_lost(s.nav_lost);
  m.triax_tail_lost(s.triax_tail_lost);
  m.nav_tail_lost(s.nav_tail_lost);
  m.triax_duplicates(s.triax_duplicates);
  m.nav_duplicates(s.nav_duplicates);
  m.sources(s.sources);
  m.sources_ended(s.sources_ended);
  m.sources_lost(s.sources_lost);
  return m;
}

inline EngineStatusMsg from_msg(const msg::EngineStatus& m) {
  EngineStatusMsg s;
  s.t_ns = m.t_ns();
  s.triax_in = m.triax_in();
  s.triax_used = m.triax_used();
  s.nav_in = m.nav_in();
  s.nav_used = m.nav_used();
  std::copy(m.rejected().begin(), m.rejected().end(), s.rejected.begin());
  s.triax_gaps = m.triax_gaps();
  s.nav_gaps = m.nav_gaps();
  s.outputs = m.outputs();
  s.outputs_flagged = m.outputs_flagged();
  s.lag_s = m.lag_s();
  s.health = m.health().to_string();
  s.drift_b0_mps2 = m.drift_b0_mps2();
  s.drift_b1_mps2_per_day = m.drift_b1_mps2_per_day();
  s.thermal_c_mps2_per_K = m.thermal_c_mps2_per_k();
  s.thermal_d_mps2_per_Kps = m.thermal_d_mps2_per_kps();
  s.triax_publishers = m.triax_publishers();
  s.nav_publishers = m.nav_publishers();
  s.triax_lost = m.triax_lost();
  s.nav_lost = m.nav_lost();
  s.triax_tail_lost = m.triax_tail_lost();
  s.nav_tail_lost = m.nav_tail_lost();
  s.triax_duplicates = m.triax_duplicates();
  s.nav_duplicates = m.nav_duplicates();
  s.sources = m.sources();
  s.sources_ended = m.sources_ended();
  s.sources_lost = m.sources_lost();
  return s;
}

inline msg::SourceStatus to_msg(const SourceStatusMsg& s) {
  msg::SourceStatus m;
  m.t_ns(s.t_ns);
  m.source_id(s.source_id);
  m.source_name(s.source_name.substr(0, kSourceNameMaxLength));
  m.end_of_stream(s.end_of_stream);
  m.has_triax(s.has_triax);
  m.has_nav(s.has_nav);
  m.triax_written(s.triax_written);
  m.triax_unmatched(s.triax_unmatched);
  m.triax_failed(s.triax_failed);
  m.triax_last_seq(s.triax_last_seq);
  m.triax_last_t_ns(s.triax_last_t_ns);
  m.nav_written(s.nav_written);
  m.nav_unmatched(s.nav_unmatched);
  m.nav_failed(s.nav_failed);
  m.nav_last_t_ns(s.nav_last_t_ns);
  return m;
}

inline SourceStatusMsg from_msg(const msg::SourceStatus& m) {
  SourceStatusMsg s;
  s.t_ns = m.t_ns();
  s.source_id = m.source_id();
  s.source_name = m.source_name().to_string();
  s.end_of_stream = m.end_of_stream();
  s.has_triax = m.has_triax();
  s.has_nav = m.has_nav();
  s.triax_written = m.triax_written();
  s.triax_unmatched = m.triax_unmatched();
  s.triax_failed = m.triax_failed();
  s.triax_last_seq = m.triax_last_seq();
  s.triax_last_t_ns = m.triax_last_t_ns();
  s.nav_written = m.nav_written();
  s.nav_unmatched = m.nav_unmatched();
  s.nav_failed = m.nav_failed();
  s.nav_last_t_ns = m.nav_last_t_ns();
  return s;
}

/// The generated PubSubType whose deserialize() returns false instead of throwing. fastcdr throws
/// BadParamException for a payload whose encapsulation is not CDR (first byte not 0, a parameter-list kind),
/// which the generated code does not catch (only NotEnoughMemoryException), and Fast DDS 2.9 calls
/// deserialize inside DataReader::take_next_sample without a try: one malformed sample from any peer would
/// unwind out of take into the reader (found by tests/fuzz/fuzz_cdr). Fast DDS drops a sample that does not
/// deserialize; the reader's seq/interval gap checks see it missing. Every reader and writer in dds.cpp
/// registers its type through this.
template <class PubSubType>
class Checked final : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const std::exception&) {
      return false;
    }
  }
};

/// CDR payload of a generated message: 4-byte encapsulation header (CDR little endian: 00 01 00 00)
/// followed by the CDR body, exactly the bytes of a DDS DATA submessage's serialized payload.
template <class PubSubType, class Msg>
std::vector<std::uint8_t> serialize(const Msg& m) {
  PubSubType type;
  Msg copy = m;  // the PubSubType interface takes void*
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) {
    throw std::runtime_error(std::string("CDR serialisation failed for ") + type.getName());
  }
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

/// The reverse of serialize; false for a payload that does not decode (truncated, wrong type).
template <class PubSubType, class Msg>
bool deserialize(const std::uint8_t* data, std::size_t size, Msg& out) {
  if (size < 4 || size > 1u << 24) return false;
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &out);
  } catch (const std::exception&) {  // fastcdr throws NotEnoughMemoryException on a short buffer
    return false;
  }
}

}  // namespace auvgrav::io::dds_convert
