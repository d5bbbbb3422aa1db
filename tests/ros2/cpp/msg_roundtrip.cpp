// Fills every message of pi3hat_moteus_int_msgs, checks the fields, then
// serialises each one with rmw_fastrtps_cpp (CDR) and checks that the
// deserialised copy is equal.  Exit status 0 means every check passed.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "pi3hat_moteus_int_msgs/msg/distributors_state.hpp"
#include "pi3hat_moteus_int_msgs/msg/joints_command.hpp"
#include "pi3hat_moteus_int_msgs/msg/joints_states.hpp"
#include "pi3hat_moteus_int_msgs/msg/packet_pass.hpp"
#include "rcutils/allocator.h"
#include "rmw/error_handling.h"
#include "rmw/rmw.h"
#include "rmw/serialized_message.h"
#include "rosidl_typesupport_cpp/message_type_support.hpp"

namespace msgs = pi3hat_moteus_int_msgs::msg;

namespace {

int g_passed = 0;
int g_failed = 0;

void check(bool ok, const std::string& what) {
  if (ok) {
    ++g_passed;
  } else {
    ++g_failed;
    std::fprintf(stderr, "FAILED: %s\n", what.c_str());
  }
}

const std::vector<std::string> kJoints = {
    "LF_WHEEL_JNT", "LH_WHEEL_JNT", "RF_WHEEL_JNT", "RH_WHEEL_JNT", "LF_HFE", "LF_KFE",
    "LH_HFE",       "LH_KFE",       "RF_HFE",       "RF_KFE",       "RH_HFE", "RH_KFE"};

// Value for joint i of a quantity; distinct per quantity so mix-ups show.
double value(std::size_t i, double base, double step) { return base + step * static_cast<double>(i); }

std::vector<double> series(std::size_t n, double base, double step) {
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(value(i, base, step));
  return out;
}

void fill_header(std_msgs::msg::Header& header, const char* frame) {
  header.stamp.sec = 1718000000;
  header.stamp.nanosec = 250000000u;
  header.frame_id = frame;
}

msgs::JointsCommand make_command() {
  msgs::JointsCommand m;
  fill_header(m.header, "base_link");
  m.name = kJoints;
  const std::size_t n = kJoints.size();
  m.position = series(n, -0.8, 0.125);
  m.velocity = series(n, 2.5, -0.25);
  m.effort = series(n, 0.0, 0.5);
  m.kp_scale = std::vector<double>(n, 1.0);
  m.kd_scale = std::vector<double>(n, 0.75);
  return m;
}

msgs::JointsStates make_states() {
  msgs::JointsStates m;
  fill_header(m.header, "base_link");
  m.name = kJoints;
  const std::size_t n = kJoints.size();
  m.position = series(n, -0.79, 0.125);
  m.velocity = series(n, 2.4, -0.25);
  m.effort = series(n, 0.1, 0.5);
  m.current = series(n, 1.5, 0.2);
  m.temperature = series(n, 31.0, 0.5);
  m.sec_enc_pos = series(n, -0.78, 0.125);
  m.sec_enc_vel = series(n, 2.3, -0.25);
  m.voltage = std::vector<double>(n, 24.2);
  m.power = series(n, 36.0, 1.5);
  return m;
}

msgs::PacketPass make_packet_pass() {
  msgs::PacketPass m;
  fill_header(m.header, "pi3hat");
  m.valid = 0.995;
  m.cycle_dur = 0.001;
  m.write2read_dur = 0.00035;
  m.name = kJoints;
  m.pack_loss = series(kJoints.size(), 0.0, 0.001);
  return m;
}

msgs::DistributorsState make_distributors() {
  msgs::DistributorsState m;
  fill_header(m.header, "base_link");
  m.name = {"power_dist_front", "power_dist_rear"};
  m.current = {12.5, 11.75};
  m.voltage = {24.1, 24.0};
  m.temperature = {38.5, 37.0};
  return m;
}

bool near(double a, double b) { return std::fabs(a - b) < 1e-12; }

bool near_all(const std::vector<double>& v, double base, double step) {
  if (v.size() != kJoints.size()) return false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!near(v[i], value(i, base, step))) return false;
  }
  return true;
}

void check_fields() {
  const auto c = make_command();
  check(c.name.size() == 12 && c.name == kJoints, "JointsCommand.name holds the 12 omniquad joints");
  check(c.name.front() == "LF_WHEEL_JNT" && c.name.back() == "RH_KFE", "JointsCommand.name order");
  check(c.header.frame_id == "base_link" && c.header.stamp.sec == 1718000000 &&
            c.header.stamp.nanosec == 250000000u,
        "JointsCommand.header");
  check(near_all(c.position, -0.8, 0.125), "JointsCommand.position");
  check(near_all(c.velocity, 2.5, -0.25), "JointsCommand.velocity");
  check(near_all(c.effort, 0.0, 0.5), "JointsCommand.effort");
  check(near_all(c.kp_scale, 1.0, 0.0), "JointsCommand.kp_scale");
  check(near_all(c.kd_scale, 0.75, 0.0), "JointsCommand.kd_scale");

  const auto s = make_states();
  check(s.name == kJoints, "JointsStates.name");
  check(near_all(s.position, -0.79, 0.125), "JointsStates.position");
  check(near_all(s.velocity, 2.4, -0.25), "JointsStates.velocity");
  check(near_all(s.effort, 0.1, 0.5), "JointsStates.effort");
  check(near_all(s.current, 1.5, 0.2), "JointsStates.current");
  check(near_all(s.temperature, 31.0, 0.5), "JointsStates.temperature");
  check(near_all(s.sec_enc_pos, -0.78, 0.125), "JointsStates.sec_enc_pos");
  check(near_all(s.sec_enc_vel, 2.3, -0.25), "JointsStates.sec_enc_vel");
  check(near_all(s.voltage, 24.2, 0.0), "JointsStates.voltage");
  check(near_all(s.power, 36.0, 1.5), "JointsStates.power");

  const auto p = make_packet_pass();
  check(near(p.valid, 0.995) && near(p.cycle_dur, 0.001) && near(p.write2read_dur, 0.00035),
        "PacketPass scalars");
  check(p.name == kJoints && near_all(p.pack_loss, 0.0, 0.001), "PacketPass arrays");

  const auto d = make_distributors();
  check(d.name.size() == 2 && d.current.size() == 2 && d.voltage.size() == 2 &&
            d.temperature.size() == 2,
        "DistributorsState sizes");
  check(near(d.current[0], 12.5) && near(d.voltage[1], 24.0) && near(d.temperature[0], 38.5),
        "DistributorsState values");

  // Defaults: a value-initialised message is empty.
  const msgs::JointsStates empty;
  check(empty.name.empty() && empty.position.empty() && empty.header.frame_id.empty(),
        "default JointsStates is empty");
  check(!(c == msgs::JointsCommand()), "filled JointsCommand differs from a default one");
}

template <typename T>
void roundtrip(const T& original, const char* type_name) {
  const rosidl_message_type_support_t* ts =
      rosidl_typesupport_cpp::get_message_type_support_handle<T>();
  check(ts != nullptr, std::string("type support handle of ") + type_name);
  if (ts == nullptr) return;

  rmw_serialized_message_t buffer = rmw_get_zero_initialized_serialized_message();
  rcutils_allocator_t allocator = rcutils_get_default_allocator();
  if (rmw_serialized_message_init(&buffer, 0u, &allocator) != RMW_RET_OK) {
    check(false, std::string("rmw_serialized_message_init for ") + type_name);
    return;
  }
  const rmw_ret_t ser = rmw_serialize(&original, ts, &buffer);
  check(ser == RMW_RET_OK, std::string("rmw_serialize ") + type_name);
  check(buffer.buffer_length > 4u, std::string("serialised ") + type_name + " is not empty");
  // The type support dispatch leaves a note in the error state while it looks
  // for the fastrtps handle, even on success.
  rmw_reset_error();
  T copy;
  const rmw_ret_t de = rmw_deserialize(&buffer, ts, &copy);
  rmw_reset_error();
  check(de == RMW_RET_OK, std::string("rmw_deserialize ") + type_name);
  check(copy == original, std::string("deserialised ") + type_name + " equals the original");
  std::printf("%s: %zu bytes of CDR\n", type_name, buffer.buffer_length);

  // Corrupt data must be rejected, not crash: truncate the buffer.
  rmw_serialized_message_t truncated = buffer;
  truncated.buffer_length = 6u;
  T junk;
  check(rmw_deserialize(&truncated, ts, &junk) != RMW_RET_OK,
        std::string("truncated ") + type_name + " is rejected");
  rmw_reset_error();
  check(rmw_serialized_message_fini(&buffer) == RMW_RET_OK, "rmw_serialized_message_fini");
}

}  // namespace

int main() {
  std::printf("package %s, rmw %s, serialization format %s\n", MSG_PACKAGE_NAME,
              rmw_get_implementation_identifier(), rmw_get_serialization_format());
  check(std::strcmp(rmw_get_implementation_identifier(), "rmw_fastrtps_cpp") == 0,
        "linked against rmw_fastrtps_cpp");
  check_fields();
  roundtrip(make_command(), "JointsCommand");
  roundtrip(make_states(), "JointsStates");
  roundtrip(make_packet_pass(), "PacketPass");
  roundtrip(make_distributors(), "DistributorsState");
  std::printf("msg_roundtrip: %d checks passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
