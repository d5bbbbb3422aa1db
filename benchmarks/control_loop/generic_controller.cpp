// See generic_controller.hpp: the runtime-configured architecture, with the generated core's
// behaviour. Decisions (staleness, homing phase boundaries) use the same expressions as the
// core so that both take the same branch at the same cycle; the arithmetic of the IK and the
// homing blend is written independently (closed form, not precomputed matrices).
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
  void configure(const Parameters & p) override
  {
    r_ = p.wheel_rad;
    const double angle = p.mecanum_angle * M_PI / 180.0;
    k_ = -std::cos(angle) / std::sin(angle);
    arm_ = p.driveshaft_y + k_ * p.driveshaft_x;
  }
  std::vector<double> inverse(double vx, double vy, double wz) const override
  {
    // Slots LF, LH, RF, RH: sx = +1 front, sy = +1 left, rho = sx * sy.
    static const double sx[4] = {1.0, -1.0, 1.0, -1.0};
    static const double sy[4] = {1.0, 1.0, -1.0, -1.0};
    std::vector<double> rates(4);
    for (std::size_t i = 0; i < 4; ++i) {
      rates[i] = (vx - sx[i] * sy[i] * k_ * vy - sy[i] * arm_ * wz) / r_;
    }
    return rates;
  }

private:
  double r_ = 0.05, k_ = 1.0, arm_ = 0.0;
};

class DifferentialIK : public WheelIK
{
public:
  void configure(const Parameters & p) override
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
  return nullptr;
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
  if (params_.feet_type == "mecanum") {
    wheel_slot_names_ = {"LF", "LH", "RF", "RH"};
  } else if (params_.feet_type == "differential") {
    wheel_slot_names_ = {"LEFT", "RIGHT"};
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
    wheel_ik_->configure(params_);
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
    }
    if (homing && has_homing_ && mode_ != HOMING) {
      start_homing(now);
    }
  }

  // Twist and its deadline.
  if (has_wheels_) {
    if (std::exchange(twist_pending_, false)) {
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
        mode_ = INACTIVE;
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
  if (!(age >= 0.0 && age <= limit)) {  // stale twist (or a clock jump back): stop
    twist_[0] = twist_[1] = twist_[2] = 0.0;
    ++counters_.stale_cycles;
  }
  const std::vector<double> rates = wheel_ik_ ? wheel_ik_->inverse(twist_[0], twist_[1], twist_[2])
                                              : std::vector<double>(wheel_groups_.size(), 0.0);
  for (std::size_t g = 0; g < wheel_groups_.size(); ++g) {
    for (const auto & jnt : wheel_groups_[g]) {
      const double sign = params_.wheel_signs.at(jnt);
      command_motor(jnt, true, measured(jnt + "/" + POSITION), sign * rates[g], 0.0, 0.0, 1.0);
    }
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
  }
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
