// The runtime-configured controller that mulinex-gen replaces, written the way the hand-written
// Mulinex omni_controller is: joint, distributor and interface names come from parameters; every
// read and write goes through a std::map<std::string, size_t> look-up by a "joint/interface" key
// built with std::string concatenation; callbacks and update() share buffers under one
// std::mutex; the wheel IK is a virtual object returning a std::vector<double>; per-joint
// references, homing targets and limits live in std::map<std::string, ...>.
//
// Its *behaviour* is that of the generated core (same state machine, guards, clamps, homing
// trajectory, sim PD law, twist motion limits with the stream-loss ramp-down, wheel saturation),
// for any number of wheels from its parameters, so that both can be fed the same inputs and
// must write the same commands: the benchmark measures the cost of the architecture, not of
// different features.
#ifndef MULINEX_BENCH__GENERIC_CONTROLLER_HPP_
#define MULINEX_BENCH__GENERIC_CONTROLLER_HPP_

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ros_fakes.hpp"

namespace generic
{

struct JointHoming
{
  double qi = 0.0;
  double qm = 0.0;
  double qf = 0.0;
};

/// One twist axis's motion limits (ROS parameters motion_limits.<axis>.max_acceleration,
/// max_deceleration, max_jerk); 0 = not limited.
struct AxisMotionLimits
{
  double max_acceleration = 0.0;
  double max_deceleration = 0.0;
  double max_jerk = 0.0;
};

/// One wheel of a drive whose wheels sit anywhere (omni, rollers), as a runtime controller reads
/// it from robot_description: the ground contact point in base_link, the ground direction a
/// positive joint rate drives it, the ground axis of its contact roller (rollers only) and its
/// radius over wheel_rad.
struct WheelGeometry
{
  double contact_x = 0.0;
  double contact_y = 0.0;
  double rolling_x = 1.0;
  double rolling_y = 0.0;
  bool has_roller = false;
  double roller_x = 0.0;
  double roller_y = 0.0;
  double scale = 1.0;
};

struct JointLimits
{
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
  double effort = 0.0;
};

/// The controller's ROS parameters (names as in the generated controllers.yaml), plus the URDF
/// facts a runtime controller reads from robot_description (joint limits, wheel axis signs).
struct Parameters
{
  std::string feet_type = "none";  // mecanum | differential | omni | rollers | none
  // wheel position -> joints: LF/LM/LH/RF/RM/RH (mecanum), LEFT/RIGHT (differential), any name
  // (omni, rollers: one joint each, its geometry in wheel_geometry)
  std::map<std::string, std::vector<std::string>> wheel_joints;
  std::map<std::string, WheelGeometry> wheel_geometry;           // joint -> URDF geometry
  std::map<std::string, double> wheel_signs;                     // joint -> +-1 (URDF axis)
  std::vector<std::string> joints;
  std::vector<std::string> distributor_names;
  std::vector<std::string> second_encoder_joints;
  std::string system_name = "Pi3Hat";
  bool sim = false;
  double wheel_rad = 0.05;
  double driveshaft_x = 0.235;
  double driveshaft_y = 0.188;
  double mecanum_angle = 135.0;
  double track_width = 0.4;
  double twist_limit_x = 0.5;
  double twist_limit_y = 0.5;
  double twist_limit_z = 1.0;
  std::map<std::string, AxisMotionLimits> motion_limits;  // "x" / "y" / "z"; absent: none
  std::string wheel_saturation = "scale_twist";            // scale_twist | clamp_wheels
  double wheel_saturation_margin = 0.0;
  std::map<std::string, double> wheel_velocity_limits;     // joint -> rad/s (URDF, motor table)
  int update_rate = 500;                                   // controller_manager update_rate
  int input_frequency = 100;
  int deadline_misses_to_inactive = 10;
  std::vector<double> homing_phases;
  std::map<std::string, JointHoming> homing_config;
  std::map<std::string, JointLimits> joint_limits;
  double sim_kp = 50.0;
  double sim_kd = 1.0;
};

/// pi3hat_moteus_int_msgs/JointsCommand, as far as the reference callback reads it.
struct JointsCommand
{
  std::vector<std::string> name;
  std::vector<double> position;
  std::vector<double> velocity;
  std::vector<double> effort;
  std::vector<double> kp_scale;
  std::vector<double> kd_scale;
};

/// Wheel IK behind a virtual interface, one rate per IK slot (a wheel position of
/// Parameters::wheel_joints, in the order configure() was given), for a positive joint axis
/// unless joint_signed(): the caller then applies the per-joint sign.
class WheelIK
{
public:
  virtual ~WheelIK() = default;
  virtual void configure(const Parameters & params, const std::vector<std::string> & slots) = 0;
  virtual std::vector<double> inverse(double vx, double vy, double wz) const = 0;
  /// The rates already hold the joint's direction (a URDF rolling direction per wheel).
  virtual bool joint_signed() const { return false; }
};
std::unique_ptr<WheelIK> create_wheel_ik(const std::string & feet_type);

/// Whether this controller models the wheels `params` describes (drive and wheel positions).
bool models_wheels(const Parameters & params);

enum ControllerState { INACTIVE = 0, HOMING, ACTIVE };

struct Counters
{
  std::uint64_t rejected_twists = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t stale_cycles = 0;
  std::uint64_t invalid_state_values = 0;
  std::uint64_t invalid_system_values = 0;  // of those: validity_loss / cycle_duration
  std::uint64_t saturated_cycles = 0;       // some wheel beyond its limit after the IK
  std::uint64_t stream_loss_ramps = 0;      // lost streams ramped down by the motion limits
};

class Controller
{
public:
  /// on_configure: read the parameters.
  explicit Controller(Parameters params);

  /// The interfaces this controller claims, built from the parameters.
  std::vector<std::string> command_interface_names() const;
  std::vector<std::string> state_interface_names() const;

  /// on_activate: build the name -> index maps from the loaned interfaces, start INACTIVE.
  void on_activate(
    std::vector<bench::StateHandle> & states, std::vector<bench::CommandHandle> & commands,
    double now);

  void update(double now);

  // Executor-side callbacks (subscriptions, services, parameter events).
  void twist_callback(double vx, double vy, double wz);
  void deadline_missed(int count);
  bool activate_service(bool data);
  bool emergency_service(bool data);
  bool homing_service(bool data);
  void joints_reference_callback(const JointsCommand & msg);
  void parameters_changed(const Parameters & params);

  int mode() const { return mode_; }
  const Counters & counters() const { return counters_; }

private:
  void configure_structure();
  void apply_tunables();
  double sample_state(const std::string & key);  // read + keep the last finite value
  double measured(const std::string & key) const;
  void set_command(const std::string & key, double value);
  void read_all_states();
  void command_motor(
    const std::string & jnt, bool wheel, double pos, double vel, double eff, double kp,
    double kd);
  void hold_measured();
  void start_homing(double now);
  void zero_all_commands();
  void update_homing(double now);
  void write_wheel_commands(double now);
  void write_leg_commands();
  void reset_motion_limits();
  void clamp_motion_limits();
  bool motion_limits_ramp() const;
  bool motion_limits_at_rest() const;
  void step_motion_limits(double now, bool stop);
  bool saturate_wheels(std::map<std::string, double> & rates) const;
  AxisMotionLimits axis_limits(const std::string & axis) const;
  double twist_limit(std::size_t k) const;

  Parameters params_;
  Parameters pending_params_;
  bool params_pending_ = false;

  std::vector<std::string> wheel_slot_names_;              // IK slot -> wheel position
  std::vector<std::vector<std::string>> wheel_groups_;     // IK slot -> joints
  std::vector<std::string> wheel_joints_;
  std::vector<std::string> leg_joints_;
  std::vector<std::string> all_motor_joints_;
  std::vector<std::string> motor_state_interfaces_;
  bool has_wheels_ = false;
  bool has_legs_ = false;
  bool has_homing_ = false;
  double input_period_ = 0.01;

  std::unique_ptr<WheelIK> wheel_ik_;

  std::vector<bench::StateHandle> * state_interfaces_ = nullptr;
  std::vector<bench::CommandHandle> * command_interfaces_ = nullptr;
  std::map<std::string, std::size_t> stt_idx_;
  std::map<std::string, std::size_t> cmd_idx_;
  std::vector<double> last_valid_;  // per state interface index

  // Shared with the callbacks, under var_mutex_.
  std::mutex var_mutex_;
  ControllerState mode_ = INACTIVE;
  bool activate_requested_ = false;
  bool emergency_requested_ = false;
  bool homing_requested_ = false;
  double base_vel_[3] = {0.0, 0.0, 0.0};
  bool twist_pending_ = false;
  std::atomic<int> dl_miss_count_{0};
  std::map<std::string, double> new_pos_, new_vel_, new_eff_, new_kp_, new_kd_;
  bool reference_pending_ = false;
  std::uint64_t unknown_reference_names_ = 0;

  // Owned by update().
  double twist_[3] = {0.0, 0.0, 0.0};
  double last_twist_time_;
  int consecutive_misses_ = 0;
  std::map<std::string, double> leg_pos_cmd_, leg_vel_cmd_, leg_eff_cmd_, leg_kp_cmd_, leg_kd_cmd_;
  std::map<std::string, double> homing_q_start_;
  std::map<std::string, double> wheel_lock_;
  double homing_start_ = 0.0;
  // The motion limits stage: per axis name ("x", "y", "z") its output and its last rate.
  struct AxisMotion
  {
    double value = 0.0;
    double rate = 0.0;
  };
  std::map<std::string, AxisMotion> limited_;
  bool limiter_started_ = false;
  double limiter_last_ = 0.0;
  bool stopping_ = false;  // the twist stream was lost: ramping down to rest, then INACTIVE
  std::map<std::string, double> wheel_rates_;  // joint -> this cycle's rate
  Counters counters_;
};

}  // namespace generic

#endif  // MULINEX_BENCH__GENERIC_CONTROLLER_HPP_
