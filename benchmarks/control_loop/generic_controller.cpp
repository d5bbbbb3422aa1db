// See generic_controller.hpp: the runtime-configured architecture, with the generated core's
// behaviour. Decisions (staleness, homing phase boundaries) use the same expressions as the
// core so that both take the same branch at the same cycle; the arithmetic of the IK and the
// homing blend is written independently (closed form, not precomputed matrices). The motion
// limits step uses the core's expressions too: its output feeds back into its next step and
// exact comparisons (on target, at rest) decide the mode, so it must round alike.
#include "generic_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace generic
{
namespace
{
constexpr char POSITION[] = "position";
constexpr char VELOCITY[] = "velocity";
constexpr char EFFORT[] = "effort";
constexpr char KP_SCALE[] = "kp_scale_value";
constexpr char KD_SCALE[] = "kd_scale_value";
constexpr char TEMPERATURE[] = "temperature";
constexpr char Q_CURRENT[] = "q_current";
constexpr char PACKAGE_LOSS[] = "package_loss";
constexpr char VOLTAGE[] = "voltage";
constexpr char CURRENT[] = "current";
constexpr char VALIDITY_LOSS[] = "validity_loss";
constexpr char CYCLE_DUR[] = "cycle_duration";

class MecanumIK : public WheelIK
{
public:
  void configure(const Parameters & p, const std::vector<std::string> & slots) override
  {
    r_ = p.wheel_rad;
    const double angle = p.mecanum_angle * M_PI / 180.0;
    const double k = -std::cos(angle) / std::sin(angle);
    // Per position: sy = +1 left; sx = +1 front, -1 hind, 0 middle (LM/RM, at x = 0). The
    // roller diagonal is the X pattern sx sy at the corners, the front pair's in the middle;
    // the yaw arm is y + rho k x.
    lateral_.clear();
    yaw_.clear();
    for (const auto & slot : slots) {
      const double sy = slot[0] == 'L' ? 1.0 : -1.0;
      const double sx = slot[1] == 'F' ? 1.0 : (slot[1] == 'H' ? -1.0 : 0.0);
      const double rho = sx != 0.0 ? sx * sy : sy;
      lateral_.push_back(rho * k);
      yaw_.push_back(sx != 0.0 ? sy * (p.driveshaft_y + k * p.driveshaft_x) : sy * p.driveshaft_y);
    }
  }
  std::vector<double> inverse(double vx, double vy, double wz) const override
  {
    std::vector<double> rates(lateral_.size());
    for (std::size_t i = 0; i < rates.size(); ++i) {
      rates[i] = (vx - lateral_[i] * vy - yaw_[i] * wz) / r_;
    }
    return rates;
  }

private:
  double r_ = 0.05;
  std::vector<double> lateral_, yaw_;
};

/// Omni and roller wheels anywhere: the contact point p moves at v + w x p; the wheel rolls
/// along d, its contact roller (axis c) slides freely across c: no slip along c gives
/// rate = (c . v_c) / (r (c . d)); an omni wheel has c = d.
class RollerWheelIK : public WheelIK
{
public:
  void configure(const Parameters & p, const std::vector<std::string> & slots) override
  {
    wheels_.clear();
    radii_.clear();
    for (const auto & slot : slots) {
      const WheelGeometry & g = p.wheel_geometry.at(p.wheel_joints.at(slot).front());
      wheels_.push_back(g);
      radii_.push_back(p.wheel_rad * g.scale);
    }
  }
  std::vector<double> inverse(double vx, double vy, double wz) const override
  {
    std::vector<double> rates(wheels_.size());
    for (std::size_t i = 0; i < rates.size(); ++i) {
      const WheelGeometry & g = wheels_[i];
      const double ux = vx - wz * g.contact_y;  // the contact point's velocity
      const double uy = vy + wz * g.contact_x;
      const double cx = g.has_roller ? g.roller_x : g.rolling_x;
      const double cy = g.has_roller ? g.roller_y : g.rolling_y;
      const double along = g.has_roller ? cx * g.rolling_x + cy * g.rolling_y : 1.0;
      rates[i] = (cx * ux + cy * uy) / (radii_[i] * along);
    }
    return rates;
  }
  bool joint_signed() const override { return true; }

private:
  std::vector<WheelGeometry> wheels_;
  std::vector<double> radii_;
};

class DifferentialIK : public WheelIK
{
public:
  void configure(
    const Parameters & p, const std::vector<std::string> & /*slots: LEFT, RIGHT*/) override
  {
    r_ = p.wheel_rad;
    half_track_ = p.track_width / 2.0;
  }
  std::vector<double> inverse(double vx, double /*vy*/, double wz) const override
  {
    return {(vx - half_track_ * wz) / r_, (vx + half_track_ * wz) / r_};  // LEFT, RIGHT
  }

private:
  double r_ = 0.05, half_track_ = 0.2;
};

// The twist axes by their parameter names (motion_limits.<axis>), in twist order.
const char * const kAxes[3] = {"x", "y", "z"};

double bounded(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

/// A motion-limit bound as the largest rate: 0 (not limited) is +infinity.
double as_rate(double bound)
{
  return bound > 0.0 ? bound : std::numeric_limits<double>::infinity();
}

/// The largest rate that, held for h and then brought down at `jerk` to `terminal`, moves the
/// output by at most `distance` (the positive root of a h + (a^2 - terminal^2) / (2 jerk) =
/// distance, written without cancellation).
double reachable(double jerk, double h, double distance, double terminal)
{
  const double c = 2.0 * jerk * distance + terminal * terminal;
  const double jh = jerk * h;
  return c / (jh + std::sqrt(jh * jh + c));
}

double quintic(double s) { return 10.0 * s * s * s - 15.0 * s * s * s * s + 6.0 * s * s * s * s * s; }
double quintic_rate(double s)
{
  const double u = s * (1.0 - s);
  return 30.0 * u * u;
}
}  // namespace

std::unique_ptr<WheelIK> create_wheel_ik(const std::string & feet_type)
{
  if (feet_type == "mecanum") {
    return std::make_unique<MecanumIK>();
  }
  if (feet_type == "differential") {
    return std::make_unique<DifferentialIK>();
  }
  if (feet_type == "omni" || feet_type == "rollers") {
    return std::make_unique<RollerWheelIK>();
  }
  return nullptr;
}

bool models_wheels(const Parameters & params)
{
  for (const auto & [slot, joints] : params.wheel_joints) {
    bool known = false;
    if (params.feet_type == "mecanum") {
      known = slot.size() == 2 && (slot[0] == 'L' || slot[0] == 'R') &&
              (slot[1] == 'F' || slot[1] == 'M' || slot[1] == 'H');
    } else if (params.feet_type == "differential") {
      known = slot == "LEFT" || slot == "RIGHT";
    } else if (params.feet_type == "omni" || params.feet_type == "rollers") {
      known = joints.size() == 1 && params.wheel_geometry.count(joints.front()) == 1;
    }
    if (!known) {
      return false;
    }
  }
  return true;
}

Controller::Controller(Parameters params)
: params_(std::move(params)), last_twist_time_(-std::numeric_limits<double>::infinity())
{
  configure_structure();
  apply_tunables();
}

void Controller::configure_structure()
{
  wheel_slot_names_.clear();
  wheel_groups_.clear();
  for (const auto & entry : params_.wheel_joints) {
    wheel_slot_names_.push_back(entry.first);
  }
  wheel_joints_.clear();
  for (const auto & slot : wheel_slot_names_) {
    const auto & joints = params_.wheel_joints.at(slot);
    wheel_groups_.push_back(joints);
    wheel_joints_.insert(wheel_joints_.end(), joints.begin(), joints.end());
  }
  leg_joints_ = params_.joints;
  all_motor_joints_ = wheel_joints_;
  all_motor_joints_.insert(all_motor_joints_.end(), leg_joints_.begin(), leg_joints_.end());
  has_wheels_ = !wheel_joints_.empty();
  has_legs_ = !leg_joints_.empty();
  has_homing_ = has_legs_ && !params_.homing_phases.empty();
  if (params_.sim) {
    motor_state_interfaces_ = {POSITION, VELOCITY, EFFORT};
  } else {
    motor_state_interfaces_ = {POSITION, VELOCITY, EFFORT, TEMPERATURE, Q_CURRENT, PACKAGE_LOSS};
  }
  wheel_ik_ = create_wheel_ik(params_.feet_type);
  for (const auto & jnt : leg_joints_) {
    leg_pos_cmd_[jnt] = 0.0;
    leg_vel_cmd_[jnt] = 0.0;
    leg_eff_cmd_[jnt] = 0.0;
    leg_kp_cmd_[jnt] = 1.0;
    leg_kd_cmd_[jnt] = 1.0;
  }
}

void Controller::apply_tunables()
{
  if (wheel_ik_) {
    wheel_ik_->configure(params_, wheel_slot_names_);
  }
  input_period_ = 1.0 / static_cast<double>(params_.input_frequency);
}

std::vector<std::string> Controller::command_interface_names() const
{
  std::vector<std::string> names;
  for (const auto & jnt : all_motor_joints_) {
    if (params_.sim) {
      const bool wheel =
        std::find(wheel_joints_.begin(), wheel_joints_.end(), jnt) != wheel_joints_.end();
      names.push_back(jnt + "/" + (wheel ? VELOCITY : EFFORT));
      continue;
    }
    const bool wheel =
      std::find(wheel_joints_.begin(), wheel_joints_.end(), jnt) != wheel_joints_.end();
    for (const char * i : {POSITION, VELOCITY, EFFORT, KP_SCALE, KD_SCALE}) {
      if (!(wheel && i == EFFORT)) {  // a wheel's feedforward torque is 0: not claimed
        names.push_back(jnt + "/" + i);
      }
    }
  }
  return names;
}

std::vector<std::string> Controller::state_interface_names() const
{
  std::vector<std::string> names;
  for (const auto & jnt : all_motor_joints_) {
    for (const auto & i : motor_state_interfaces_) {
      names.push_back(jnt + "/" + i);
    }
  }
  for (const auto & jnt : params_.second_encoder_joints) {
    names.push_back(jnt + "_second_encoder/" + POSITION);
    names.push_back(jnt + "_second_encoder/" + VELOCITY);
  }
  for (const auto & dist : params_.distributor_names) {
    for (const char * i : {VOLTAGE, CURRENT, TEMPERATURE}) {
      names.push_back(dist + "/" + i);
    }
  }
  if (!params_.sim) {
    names.push_back(params_.system_name + "/" + VALIDITY_LOSS);
    names.push_back(params_.system_name + "/" + CYCLE_DUR);
  }
  return names;
}

void Controller::on_activate(
  std::vector<bench::StateHandle> & states, std::vector<bench::CommandHandle> & commands,
  double now)
{
  state_interfaces_ = &states;
  command_interfaces_ = &commands;
  cmd_idx_.clear();
  for (std::size_t i = 0; i < commands.size(); ++i) {
    cmd_idx_[commands[i].prefix + "/" + commands[i].interface] = i;
  }
  stt_idx_.clear();
  for (std::size_t i = 0; i < states.size(); ++i) {
    stt_idx_[states[i].prefix + "/" + states[i].interface] = i;
  }
  last_valid_.assign(states.size(), 0.0);
  {
    std::lock_guard<std::mutex> lock(var_mutex_);
    mode_ = INACTIVE;
    activate_requested_ = emergency_requested_ = homing_requested_ = false;
    twist_pending_ = false;
    reference_pending_ = false;
  }
  dl_miss_count_ = 0;
  counters_ = Counters{};
  consecutive_misses_ = 0;
  twist_[0] = twist_[1] = twist_[2] = 0.0;
  last_twist_time_ = -std::numeric_limits<double>::infinity();
  reset_motion_limits();
  read_all_states();
  counters_ = Counters{};
  hold_measured();
  update(now);  // INACTIVE: motors released
}

double Controller::sample_state(const std::string & key)
{
  auto it = stt_idx_.find(key);
  if (it == stt_idx_.end()) {
    return 0.0;
  }
  const double v = (*state_interfaces_)[it->second].get_value();
  if (std::isfinite(v)) {
    last_valid_[it->second] = v;
  } else {
    ++counters_.invalid_state_values;
  }
  return last_valid_[it->second];
}

double Controller::measured(const std::string & key) const
{
  auto it = stt_idx_.find(key);
  return it != stt_idx_.end() ? last_valid_[it->second] : 0.0;
}

void Controller::set_command(const std::string & key, double value)
{
  auto it = cmd_idx_.find(key);
  if (it != cmd_idx_.end()) {
    (void)(*command_interfaces_)[it->second].set_value(value);  // refused: retried next cycle
  }
}

void Controller::read_all_states()
{
  // Everything the controller publishes (joint states, performance, distributors).
  for (const auto & jnt : all_motor_joints_) {
    for (const auto & i : motor_state_interfaces_) {
      sample_state(jnt + "/" + i);
    }
  }
  for (const auto & jnt : params_.second_encoder_joints) {
    sample_state(jnt + "_second_encoder/" + POSITION);
    sample_state(jnt + "_second_encoder/" + VELOCITY);
  }
  for (const auto & dist : params_.distributor_names) {
    sample_state(dist + "/" + VOLTAGE);
    sample_state(dist + "/" + CURRENT);
    sample_state(dist + "/" + TEMPERATURE);
  }
  if (!params_.sim) {
    const std::uint64_t before = counters_.invalid_state_values;
    sample_state(params_.system_name + "/" + VALIDITY_LOSS);
    sample_state(params_.system_name + "/" + CYCLE_DUR);
    counters_.invalid_system_values += counters_.invalid_state_values - before;
  }
}

void Controller::command_motor(
  const std::string & jnt, bool wheel, double pos, double vel, double eff, double kp, double kd)
{
  if (!params_.sim) {
    set_command(jnt + "/" + POSITION, pos);
    set_command(jnt + "/" + VELOCITY, vel);
    if (!wheel) {
      set_command(jnt + "/" + EFFORT, eff);
    }
    set_command(jnt + "/" + KP_SCALE, kp);
    set_command(jnt + "/" + KD_SCALE, kd);
  } else if (wheel) {
    set_command(jnt + "/" + VELOCITY, vel);
  } else {
    const double tau = kp * params_.sim_kp * (pos - measured(jnt + "/" + POSITION)) +
                       kd * params_.sim_kd * (vel - measured(jnt + "/" + VELOCITY)) + eff;
    set_command(jnt + "/" + EFFORT, tau);
  }
}

void Controller::hold_measured()
{
  for (const auto & jnt : leg_joints_) {
    const JointLimits & lim = params_.joint_limits.at(jnt);
    leg_pos_cmd_[jnt] = std::clamp(measured(jnt + "/" + POSITION), lim.lower, lim.upper);
    leg_vel_cmd_[jnt] = 0.0;
    leg_eff_cmd_[jnt] = 0.0;
    leg_kp_cmd_[jnt] = 1.0;
    leg_kd_cmd_[jnt] = 1.0;
  }
}

void Controller::start_homing(double now)
{
  // From the measured positions (INACTIVE) or the last commanded ones (ACTIVE), as
  // omni_controller's rest/stand transitions do.
  const bool active = mode_ == ACTIVE;
  mode_ = HOMING;
  homing_start_ = now;
  for (const auto & jnt : leg_joints_) {
    const JointLimits & lim = params_.joint_limits.at(jnt);
    homing_q_start_[jnt] = std::clamp(active ? leg_pos_cmd_[jnt] : measured(jnt + "/" + POSITION),
                                      lim.lower, lim.upper);
  }
  for (const auto & jnt : wheel_joints_) {
    wheel_lock_[jnt] = measured(jnt + "/" + POSITION);
  }
}

void Controller::update(double now)
{
  read_all_states();

  std::lock_guard<std::mutex> lock(var_mutex_);
  if (params_pending_ && mode_ != HOMING) {  // never change a running trajectory
    params_ = pending_params_;
    params_pending_ = false;
    apply_tunables();
    // New limits apply to the twist being held, too.
    twist_[0] = std::clamp(twist_[0], -params_.twist_limit_x, params_.twist_limit_x);
    twist_[1] = std::clamp(twist_[1], -params_.twist_limit_y, params_.twist_limit_y);
    twist_[2] = std::clamp(twist_[2], -params_.twist_limit_z, params_.twist_limit_z);
    clamp_motion_limits();
  }

  // Service requests since the last cycle; emergency wins.
  const bool emergency = std::exchange(emergency_requested_, false);
  const bool activate = std::exchange(activate_requested_, false);
  const bool homing = std::exchange(homing_requested_, false);
  if (emergency) {
    mode_ = INACTIVE;
  } else {
    if (activate && mode_ == INACTIVE) {
      mode_ = ACTIVE;
      hold_measured();
      twist_[0] = twist_[1] = twist_[2] = 0.0;
      last_twist_time_ = -std::numeric_limits<double>::infinity();
      consecutive_misses_ = 0;
      reset_motion_limits();
    }
    if (homing && has_homing_ && mode_ != HOMING) {
      start_homing(now);
    }
  }

  // Twist and its deadline.
  if (has_wheels_) {
    // While a lost stream ramps down, new twists wait (they are neither taken nor rejected).
    if (std::exchange(twist_pending_, false) && !stopping_) {
      if (std::isfinite(base_vel_[0]) && std::isfinite(base_vel_[1]) &&
          std::isfinite(base_vel_[2])) {
        twist_[0] = std::clamp(base_vel_[0], -params_.twist_limit_x, params_.twist_limit_x);
        twist_[1] = std::clamp(base_vel_[1], -params_.twist_limit_y, params_.twist_limit_y);
        twist_[2] = std::clamp(base_vel_[2], -params_.twist_limit_z, params_.twist_limit_z);
        last_twist_time_ = now;
        consecutive_misses_ = 0;
      } else {
        ++counters_.rejected_twists;
      }
    }
    const int misses = dl_miss_count_.exchange(0);
    if (misses > 0) {
      counters_.deadline_misses += static_cast<std::uint64_t>(misses);
      consecutive_misses_ += misses;
      if (mode_ == ACTIVE && consecutive_misses_ >= params_.deadline_misses_to_inactive) {
        // Lost stream: ramp down with the deceleration bounds if some moving axis has one
        // (ACTIVE until at rest), else INACTIVE at once.
        if (stopping_ || motion_limits_ramp()) {
          counters_.stream_loss_ramps += stopping_ ? 0U : 1U;
          stopping_ = true;
          twist_[0] = twist_[1] = twist_[2] = 0.0;
        } else {
          mode_ = INACTIVE;
        }
      }
    }
  }

  // Joint references received since the last cycle: applied in ACTIVE only.
  if (std::exchange(reference_pending_, false)) {
    if (mode_ == ACTIVE) {
      for (const auto & [jnt, v] : new_pos_) leg_pos_cmd_[jnt] = v;
      for (const auto & [jnt, v] : new_vel_) leg_vel_cmd_[jnt] = v;
      for (const auto & [jnt, v] : new_eff_) leg_eff_cmd_[jnt] = v;
      for (const auto & [jnt, v] : new_kp_) leg_kp_cmd_[jnt] = v;
      for (const auto & [jnt, v] : new_kd_) leg_kd_cmd_[jnt] = v;
    }
    new_pos_.clear();
    new_vel_.clear();
    new_eff_.clear();
    new_kp_.clear();
    new_kd_.clear();
  }

  switch (mode_) {
    case INACTIVE:
      zero_all_commands();
      break;
    case HOMING:
      update_homing(now);
      break;
    case ACTIVE:
      if (has_wheels_) {
        write_wheel_commands(now);
      }
      if (has_legs_) {
        write_leg_commands();
      }
      if (stopping_ && motion_limits_at_rest()) {  // the ramp after a lost stream ended
        mode_ = INACTIVE;
        zero_all_commands();
      }
      break;
  }
}

void Controller::zero_all_commands()
{
  for (const auto & jnt : wheel_joints_) {
    command_motor(jnt, true, 0.0, 0.0, 0.0, 0.0, 1.0);
  }
  for (const auto & jnt : leg_joints_) {
    command_motor(jnt, false, 0.0, 0.0, 0.0, 0.0, 1.0);
  }
}

void Controller::write_wheel_commands(double now)
{
  const double age = now - last_twist_time_;
  const double limit =
    static_cast<double>(params_.deadline_misses_to_inactive) * input_period_;
  const bool stale = !(age >= 0.0 && age <= limit);
  if (stale) {  // stale twist (or a clock jump back): stop
    twist_[0] = twist_[1] = twist_[2] = 0.0;
    ++counters_.stale_cycles;
  }
  step_motion_limits(now, stale || stopping_);  // a stop ramps only with a deceleration bound
  const double vx = limited_["x"].value, vy = limited_["y"].value, wz = limited_["z"].value;
  const std::vector<double> slot_rates = wheel_ik_ ? wheel_ik_->inverse(vx, vy, wz)
                                                   : std::vector<double>(wheel_groups_.size(), 0.0);
  std::map<std::string, double> & rates = wheel_rates_;  // joint -> rate
  for (std::size_t g = 0; g < wheel_groups_.size(); ++g) {
    for (const auto & jnt : wheel_groups_[g]) {
      const bool signed_rows = wheel_ik_ && wheel_ik_->joint_signed();
      const double sign = signed_rows ? 1.0 : params_.wheel_signs.at(jnt);
      rates[jnt] = sign * slot_rates[g];
    }
  }
  if (saturate_wheels(rates)) {
    ++counters_.saturated_cycles;
  }
  for (const auto & jnt : wheel_joints_) {
    command_motor(jnt, true, measured(jnt + "/" + POSITION), rates[jnt], 0.0, 0.0, 1.0);
  }
}

void Controller::write_leg_commands()
{
  for (const auto & jnt : leg_joints_) {
    const JointLimits & lim = params_.joint_limits.at(jnt);
    command_motor(
      jnt, false, std::clamp(leg_pos_cmd_[jnt], lim.lower, lim.upper),
      std::clamp(leg_vel_cmd_[jnt], -lim.velocity, lim.velocity),
      std::clamp(leg_eff_cmd_[jnt], -lim.effort, lim.effort), std::clamp(leg_kp_cmd_[jnt], 0.0, 1.0),
      std::clamp(leg_kd_cmd_[jnt], 0.0, 1.0));
  }
}

void Controller::update_homing(double now)
{
  const std::vector<double> & phases = params_.homing_phases;
  const double elapsed = std::max(0.0, now - homing_start_);
  const bool two = phases.size() == 2;
  const double t1 = phases[0];
  const double total = two ? t1 + phases[1] : t1;
  const bool done = !(elapsed < total);
  const bool first = !done && (!two || elapsed < t1);
  const double duration = first ? t1 : (two ? phases[1] : t1);
  const double s = done ? 1.0 : std::clamp((first ? elapsed : elapsed - t1) / duration, 0.0, 1.0);

  for (const auto & jnt : wheel_joints_) {  // wheels locked where they stood
    command_motor(jnt, true, wheel_lock_[jnt], 0.0, 0.0, 1.0, 1.0);
  }
  for (const auto & jnt : leg_joints_) {
    const JointHoming & cfg = params_.homing_config.at(jnt);
    const JointLimits & lim = params_.joint_limits.at(jnt);
    const double from = (first || !two) ? homing_q_start_[jnt] : cfg.qm;
    const double to = (first && two) ? cfg.qm : cfg.qf;
    const double q = done ? cfg.qf : std::clamp(from + (to - from) * quintic(s), lim.lower, lim.upper);
    const double v =
      done ? 0.0 : std::clamp((to - from) * quintic_rate(s) / duration, -lim.velocity, lim.velocity);
    command_motor(jnt, false, q, v, 0.0, 1.0, 1.0);
  }
  if (done) {
    mode_ = ACTIVE;
    for (const auto & jnt : leg_joints_) {
      leg_pos_cmd_[jnt] = params_.homing_config.at(jnt).qf;
      leg_vel_cmd_[jnt] = 0.0;
      leg_eff_cmd_[jnt] = 0.0;
      leg_kp_cmd_[jnt] = 1.0;
      leg_kd_cmd_[jnt] = 1.0;
    }
    twist_[0] = twist_[1] = twist_[2] = 0.0;
    last_twist_time_ = -std::numeric_limits<double>::infinity();
    consecutive_misses_ = 0;  // misses while homing do not count
    reset_motion_limits();
  }
}

// ---- motion limits (rate and jerk of the twist per axis) and wheel saturation --------------

AxisMotionLimits Controller::axis_limits(const std::string & axis) const
{
  auto it = params_.motion_limits.find(axis);
  return it != params_.motion_limits.end() ? it->second : AxisMotionLimits{};
}

double Controller::twist_limit(std::size_t k) const
{
  return k == 0 ? params_.twist_limit_x : (k == 1 ? params_.twist_limit_y : params_.twist_limit_z);
}

void Controller::reset_motion_limits()
{
  for (const char * axis : kAxes) {
    limited_[axis] = AxisMotion{};
  }
  limiter_started_ = false;
  stopping_ = false;
}

void Controller::clamp_motion_limits()
{
  // Twist limits win over the rate bounds: a clamped axis restarts from rest in its rate.
  for (std::size_t k = 0; k < 3; ++k) {
    AxisMotion & m = limited_[kAxes[k]];
    const double clamped = bounded(m.value, -twist_limit(k), twist_limit(k));
    if (clamped != m.value) {
      m.value = clamped;
      m.rate = 0.0;
    }
  }
}

bool Controller::motion_limits_ramp() const
{
  for (const auto & [axis, m] : limited_) {
    if (axis_limits(axis).max_deceleration > 0.0 && m.value != 0.0) {
      return true;
    }
  }
  return false;
}

bool Controller::motion_limits_at_rest() const
{
  for (const auto & [axis, m] : limited_) {
    if (m.value != 0.0) {
      return false;
    }
  }
  return true;
}

void Controller::step_motion_limits(double now, bool stop)
{
  if (!std::isfinite(now)) {
    return;
  }
  // A late cycle steps as if it had lasted four controller_manager periods.
  const double longest = 4.0 / static_cast<double>(params_.update_rate);
  const double h = limiter_started_ ? std::min(now - limiter_last_, longest) : 0.0;
  limiter_started_ = true;
  limiter_last_ = now;
  for (std::size_t k = 0; k < 3; ++k) {
    const AxisMotionLimits lim = axis_limits(kAxes[k]);
    AxisMotion & m = limited_[kAxes[k]];
    const double target = twist_[k];
    const bool limited = lim.max_acceleration > 0.0 || lim.max_deceleration > 0.0 ||
                         lim.max_jerk > 0.0;
    if (!limited || (stop && !(lim.max_deceleration > 0.0))) {  // follows at once
      m.value = target;
      m.rate = 0.0;
      continue;
    }
    if (!(h > 0.0)) {  // no time passed (or the clock went back): nothing moves
      continue;
    }
    // Towards zero the deceleration bounds the step (the acceleration without one).
    const double braking =
      as_rate(lim.max_deceleration > 0.0 ? lim.max_deceleration : lim.max_acceleration);
    const double away = as_rate(lim.max_acceleration);
    const double up = m.value < 0.0 ? braking : away;
    const double down = m.value > 0.0 ? braking : away;
    const double e = target - m.value;
    double want = e / h;
    if (lim.max_jerk > 0.0) {
      const double j = lim.max_jerk;
      double reach = reachable(j, h, std::abs(e), 0.0);
      if (target * m.value < 0.0 && std::isfinite(away)) {  // a reversal crosses zero slowly
        reach = std::min(reach, std::max(away, reachable(j, h, std::abs(m.value), away)));
      }
      want = std::copysign(std::min(reach, std::abs(e) / h), e);
      want = bounded(want, m.rate - j * h, m.rate + j * h);
    }
    const double rate = bounded(want, -down, up);
    m.value = rate == e / h ? target : m.value + rate * h;
    m.rate = rate;
  }
  clamp_motion_limits();
}

bool Controller::saturate_wheels(std::map<std::string, double> & rates) const
{
  bool beyond = false;
  const double keep = 1.0 - params_.wheel_saturation_margin;
  const bool scale = params_.wheel_saturation != "clamp_wheels";
  double s = 1.0;
  std::string binding;
  if (scale) {  // the largest s in (0, 1] that brings every wheel within its limit
    for (const auto & jnt : wheel_joints_) {
      const double limit = params_.wheel_velocity_limits.at(jnt) * keep;
      const double w = std::abs(rates[jnt]);
      if (w > limit && limit / w < s) {
        s = limit / w;
        binding = jnt;
      }
    }
  }
  for (const auto & jnt : wheel_joints_) {
    const double limit = params_.wheel_velocity_limits.at(jnt) * keep;
    double & r = rates[jnt];
    beyond = beyond || std::abs(r) > limit;
    r = bounded(jnt == binding ? std::copysign(limit, r) : s * r, -limit, limit);
  }
  return beyond;
}

// ---- callbacks -------------------------------------------------------------------------------

void Controller::twist_callback(double vx, double vy, double wz)
{
  std::lock_guard<std::mutex> lock(var_mutex_);
  base_vel_[0] = vx;
  base_vel_[1] = vy;
  base_vel_[2] = wz;
  twist_pending_ = true;
}

void Controller::deadline_missed(int count) { dl_miss_count_ += count; }

bool Controller::activate_service(bool data)
{
  std::lock_guard<std::mutex> lock(var_mutex_);
  if (!data || mode_ != INACTIVE) {
    return false;
  }
  activate_requested_ = true;
  return true;
}

bool Controller::emergency_service(bool data)
{
  std::lock_guard<std::mutex> lock(var_mutex_);
  if (!data) {
    return false;
  }
  emergency_requested_ = true;
  return true;
}

bool Controller::homing_service(bool data)
{
  std::lock_guard<std::mutex> lock(var_mutex_);
  if (!data || !has_homing_ || mode_ == HOMING) {
    return false;
  }
  homing_requested_ = true;
  return true;
}

void Controller::joints_reference_callback(const JointsCommand & msg)
{
  std::lock_guard<std::mutex> lock(var_mutex_);
  auto take = [](const std::vector<double> & values, std::size_t i, const std::string & name,
                 std::map<std::string, double> & into) {
    if (i < values.size() && std::isfinite(values[i])) {
      into[name] = values[i];
    }
  };
  for (std::size_t i = 0; i < msg.name.size(); ++i) {
    const std::string & name = msg.name[i];
    if (leg_pos_cmd_.count(name) == 0) {
      ++unknown_reference_names_;
      continue;
    }
    take(msg.position, i, name, new_pos_);
    take(msg.velocity, i, name, new_vel_);
    take(msg.effort, i, name, new_eff_);
    take(msg.kp_scale, i, name, new_kp_);
    take(msg.kd_scale, i, name, new_kd_);
  }
  reference_pending_ = true;
}

void Controller::parameters_changed(const Parameters & params)
{
  std::lock_guard<std::mutex> lock(var_mutex_);
  pending_params_ = params;
  params_pending_ = true;
}

}  // namespace generic
