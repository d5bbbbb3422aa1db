#!/usr/bin/env python3
"""Write the benchmark translation unit of one generated robot: bench_<robot>.cpp.

It pastes, verbatim, from the generated package
  * the adapter's interface tables and layout constants (kCommandInterfaces, kStateInterfaces,
    kMotorStates, ...) from src/<robot>_controller.cpp,
  * the adapter's real-time methods read_state(), write_commands() and update() from the
    same file, and its hand-over members (RealtimeBuffers, atomics, core_, state_,
    commands_, the publish snapshot hand-over and the messages) from
    include/<robot>_controller/<robot>_controller.hpp,
  * its publishing: hand_over() (update()'s side), the publisher thread's publishing_loop(),
    subscribed_topics() and publish(snapshot), and the messages' sizing from on_configure();
    and, rewritten from the same publish() body, today's publishing for comparison: each topic
    filled in update() through its own realtime_tools RealtimePublisher (publishers.hpp),
into a ROS-free `Adapter` class compiled against ros_fakes.hpp, so that the benchmark times
exactly the adapter code the generator emits around the core. The runtime-configured
(generic) controller is configured from the generated config/<robot>_controllers.yaml, the
parameter file such a controller is given.

Fails with a message naming the construct it could not find (the templates changed): then
update this script, not the generated code.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import textwrap
from pathlib import Path

import yaml


class ExtractError(Exception):
    pass


def _matching_brace(text: str, open_at: int) -> int:
    """Index just past the brace that closes the one at `open_at` (strings/comments skipped)."""
    depth, i, n = 0, open_at, len(text)
    while i < n:
        c = text[i]
        if c == "/" and text.startswith("//", i):
            i = text.index("\n", i)
            continue
        if c == "/" and text.startswith("/*", i):
            i = text.index("*/", i) + 2
            continue
        if c in "\"'":
            j = i + 1
            while text[j] != c:
                j += 2 if text[j] == "\\" else 1
            i = j + 1
            continue
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    raise ExtractError("unbalanced braces")


def method(source: str, cls: str, name: str) -> str:
    """The definition of Class::name(...) { ... }, with the `Class::` qualifier removed."""
    # (the return type on the line before when clang-format broke a long signature there)
    m = re.search(rf"^((?:[\w:<>]+\n)?[^\n;{{}}]*?)\b{cls}::{name}\(", source, re.M)
    if m is None:
        raise ExtractError(f"{cls}::{name}() not found")
    body_open = source.index("{", m.end())
    end = _matching_brace(source, body_open)
    return source[m.start():end].replace(f"{cls}::{name}(", f"{name}(", 1)


def cycle(source: str, cls: str) -> str:
    """The real-time cycle's methods, verbatim: take_topics() and step(), and update() — or,
    for a chainable controller, update_reference_from_subscribers() (both distros' signatures
    under their #if) and update_and_write_commands(), with update() as ros2_control's
    ChainableControllerInterface::update() runs them outside chained mode."""
    parts = [method(source, cls, "take_topics"), method(source, cls, "step")]
    if re.search(rf"\b{cls}::update\(", source):
        return "\n\n".join([method(source, cls, "update"), *parts])
    m = re.search(rf"^#if defined\(\w+\)\n(?:[\w:<>]+\n)?[^\n]*\b{cls}::"
                  r"update_reference_from_subscribers\(", source, re.M)
    if m is None:
        raise ExtractError(f"neither {cls}::update() nor "
                           f"{cls}::update_reference_from_subscribers() found")
    end = _matching_brace(source, source.index("{", m.end()))
    references = source[m.start():end].replace(f"{cls}::", "")
    chained = [
        "// ros2_control's ChainableControllerInterface::update(), outside chained mode (the",
        "// bench times the topic path): the references from the subscribers, then the commands.",
        "controller_interface::return_type update(const rclcpp::Time & time, "
        "const rclcpp::Duration & period)",
        "{",
        "#if defined(" + m.group(0).split("(")[1].split(")")[0] + ")",
        "  update_reference_from_subscribers(time, period);",
        "#else",
        "  update_reference_from_subscribers();",
        "#endif",
        "  return update_and_write_commands(time, period);",
        "}",
        "bool is_in_chained_mode() const { return false; }",
        "std::vector<double> reference_interfaces_;  // ChainableControllerInterface's",
    ]
    return "\n\n".join(["\n".join(chained), references,
                         method(source, cls, "update_and_write_commands"), *parts])


def layout_block(source: str) -> str:
    """Interface tables and layout constants: from kCommandInterfaces to the first helper."""
    start = re.search(r"^constexpr std::array<const char \*, \d+> kCommandInterfaces", source, re.M)
    end = re.search(r"^template <std::size_t N>", source, re.M)
    if start is None or end is None or end.start() < start.start():
        raise ExtractError("interface tables (kCommandInterfaces ... template <std::size_t N>) "
                           "not found")
    return source[start.start():end.start()].rstrip() + "\n"


def string_table(source: str, name: str) -> list[str]:
    m = re.search(rf"{name}\{{\{{(.*?)\}}\}};", source, re.S)
    if m is None:
        raise ExtractError(f"{name} not found")
    return re.findall(r'"([^"]*)"', m.group(1))


_DROP = ("SharedPtr", "unique_ptr", "shared_ptr", "rclcpp::", "RealtimePublisher", "services_")


def message_includes(header: str) -> str:
    """The adapter's message headers (not the services')."""
    return "\n".join(re.findall(r'^#include "\w+/msg/\w+\.hpp"$', header, re.M)) + "\n"


def message_aliases(header: str) -> str:
    return "\n".join(f"  {m.group(0).strip()}" for m in
                     re.finditer(r"^\s*using \w+ = \w+::msg::\w+;$", header, re.M)) + "\n"


_CREATE = re.compile(r"(\w+)_publisher_ =\s*node->create_publisher<([\w:]+)>\([^;]*\);")


def publishers(source: str) -> list[tuple[str, str]]:
    """(key, message type) of every publisher, in creation order."""
    return _CREATE.findall(source)


def sizing(source: str) -> str:
    """on_configure()'s publisher block: the bench's publishers, the messages sized as there."""
    m = re.search(r"^  const std::vector<std::string> motors = .*?^  \(void\)nan;$", source,
                  re.M | re.S)
    if m is None:
        raise ExtractError("the publishers' block of on_configure() (motors ... (void)nan;) "
                           "not found")
    return _CREATE.sub(lambda c: f"{c.group(1)}_publisher_ = std::make_shared<bench::Publisher<"
                       f"{c.group(2)}>>();", m.group(0))


def periods(source: str, params: dict[str, object]) -> str:
    """on_configure()'s topic periods, from the controller's parameter file."""
    out = []
    for index, name in re.findall(
            r"topic_periods_\[(\d+)\] =\s*core::period_ns\(params_\.([\w.]+)\);", source):
        value: object = params
        for part in name.split("."):
            value = value.get(part, 0.0) if isinstance(value, dict) else 0.0
        out.append(f"topic_periods_[{index}] = core::period_ns({cpp_num(value)});  // {name}")
    if not out:
        raise ExtractError("topic_periods_[i] = core::period_ns(params_...) not found")
    return "\n".join(out)


def carries(hand_over: str) -> str:
    """hand_over()'s copies into the snapshot (snap.<member> = <source>;)."""
    lines = [m.group(0).strip() for m in re.finditer(r"^\s*snap\.(\w+) = .*;$", hand_over, re.M)
             if m.group(1) not in ("stamp_ns", "cycle", "due")]
    if not lines:
        raise ExtractError("hand_over()'s snap.<member> = ...; copies not found")
    return "\n    ".join(lines)


def per_topic(publish: str) -> str:
    """publish(snapshot)'s body as today's adapter ran it in update(): each due topic try-locks
    its RealtimePublisher, fills its msg_ and unlockAndPublish()es it."""
    body = publish[publish.index("{") + 1:publish.rindex("}")]
    body, n = re.subn(
        r"if \(\(snap\.due & core::(\w+)\) != 0U\) \{\n(\s*)([\w:]+) & m = (\w+)_msg_;",
        lambda m: (f"if ((snap.due & core::{m.group(1)}) != 0U && {m.group(4)}_rt_->trylock()) "
                   f"{{\n{m.group(2)}{m.group(3)} & m = {m.group(4)}_rt_->msg_;"), body)
    body, k = re.subn(r"(\w+)_publisher_->publish\(m\);", r"\1_rt_->unlockAndPublish();", body)
    if n == 0 or n != k:
        raise ExtractError("publish(snapshot)'s per-topic blocks (if ((snap.due & core::kTopic..."
                           ") { T & m = <key>_msg_; ... <key>_publisher_->publish(m); }) not found")
    return "{" + body + "}"


def members(header: str, cls: str) -> str:
    """The hand-over members of the adapter class, from `core::Core core_;` to the class end."""
    cm = re.search(rf"^class {cls}\b[^{{]*\{{", header, re.M)
    if cm is None:
        raise ExtractError(f"class {cls} not found in the header")
    class_end = _matching_brace(header, cm.end() - 1)
    body = header[cm.end():class_end - 1]
    start = re.search(r"^\s*core::Core core_;", body, re.M)
    if start is None:
        raise ExtractError("member `core::Core core_;` not found")
    # A declaration clang-format split over lines is one statement: dropped or kept whole.
    statements: list[str] = []
    pending = ""
    for line in body[start.start():].splitlines():
        pending = f"{pending} {line.strip()}" if pending else line
        code = line.split("//")[0].strip()  # members hold no "//" in a string
        if not code or code.endswith((";", "{", "}", ":")):
            statements.append(pending)
            pending = ""
    kept = [line for line in statements + ([pending] if pending else [])
            if not any(d in line for d in _DROP)]
    return textwrap.dedent("\n".join(kept)) + "\n"


def cpp_str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def cpp_num(x: object) -> str:
    if isinstance(x, bool):
        raise ExtractError("number expected")
    return repr(float(x))  # type: ignore[arg-type]


def cpp_strings(items: list[str]) -> str:
    return "{" + ", ".join(cpp_str(s) for s in items) + "}"


def controller_parameters(config: Path) -> dict[str, object]:
    """The generated controller's section: the one the controller_manager loads with a type
    other than the joint_state_broadcaster the file also configures."""
    data = yaml.safe_load(config.read_text(encoding="utf-8"))
    manager = data.get("controller_manager", {}).get("ros__parameters", {})
    for key, value in data.items():
        loaded = manager.get(key)
        if (isinstance(loaded, dict) and not str(loaded.get("type", "")).startswith(
                "joint_state_broadcaster/") and isinstance(value, dict)
                and "ros__parameters" in value):
            return dict(value["ros__parameters"])
    raise ExtractError(f"{config}: no controller ros__parameters")


ROOT = Path(__file__).resolve().parents[2]


def wheel_geometry(robot: str) -> list[str]:
    """C++ statements filling `p.wheel_geometry` for a drive whose wheels sit anywhere (omni,
    rollers): per wheel joint what a runtime controller reads from robot_description (contact
    point, rolling direction of a positive rate, contact roller axis, radius ratio). Read from
    robots/<robot>/robot.yaml's URDF with the generator's own geometry reader (Pinocchio); a
    robot run.py generated for the bench only (a feature twin) is found in its folder,
    $MULINEX_BENCH_DESCRIPTIONS."""
    from generator.pipeline import describe  # the project's venv runs this script

    extra = os.environ.get("MULINEX_BENCH_DESCRIPTIONS")
    folders = [Path(extra) / robot] if extra else []
    found = next((f for f in [*folders, ROOT / "robots" / robot] if f.is_dir()), None)
    if found is None:
        raise ExtractError(f"robots/{robot}: no description")
    kin = describe(found).kinematics
    if kin is None or not kin.rows:
        raise ExtractError(f"robots/{robot}: no wheel geometry from the URDF")
    out = []
    for row in kin.rows:
        roller = row.roller
        values = [row.contact[0], row.contact[1], row.rolling[0], row.rolling[1]]
        fields = ", ".join(cpp_num(v) for v in values)
        extra = (f"true, {cpp_num(roller[0])}, {cpp_num(roller[1])}" if roller is not None
                 else "false, 0.0, 0.0")
        out.append(f"p.wheel_geometry[{cpp_str(row.joint)}] = "
                   f"{{{fields}, {extra}, {cpp_num(row.scale)}}};")
    return out


def update_rate(config: Path) -> int:
    """The controller_manager's update_rate [Hz] (the generic controller's motion limits bound a
    late cycle's step by four of its periods)."""
    data = yaml.safe_load(config.read_text(encoding="utf-8"))
    return int(data["controller_manager"]["ros__parameters"]["update_rate"])


def generic_parameters(p: dict[str, object], system_name: str, rate: int) -> str:
    """C++ statements filling `generic::Parameters p` from the controller parameters."""
    out = [f"p.feet_type = {cpp_str(str(p['feet_type']))};", f"p.update_rate = {rate};"]
    wheels = p.get("wheel_joints") or {}
    assert isinstance(wheels, dict)
    for slot, joints in wheels.items():
        names = joints if isinstance(joints, list) else [joints]
        out.append(f"p.wheel_joints[{cpp_str(slot)}] = {cpp_strings(names)};")
    for key in ("joints", "distributor_names", "second_encoder_joints"):
        out.append(f"p.{key} = {cpp_strings(list(p.get(key) or []))};")  # type: ignore[arg-type]
    out.append(f"p.system_name = {cpp_str(system_name)};")
    out.append(f"p.sim = {'true' if p.get('sim') else 'false'};")
    for key in ("wheel_rad", "driveshaft_x", "driveshaft_y", "mecanum_angle", "track_width",
                "sim_kp", "sim_kd"):
        if key in p:
            out.append(f"p.{key} = {cpp_num(p[key])};")
    for axis in "xyz":
        out.append(f"p.twist_limit_{axis} = {cpp_num(p.get(f'twist_max_{axis}', 0.0))};")
    if "wheel_saturation" in p:
        out.append(f"p.wheel_saturation = {cpp_str(str(p['wheel_saturation']))};")
        out.append(f"p.wheel_saturation_margin = {cpp_num(p.get('wheel_saturation_margin', 0.0))};")
    limits = p.get("motion_limits") or {}
    assert isinstance(limits, dict)
    for axis, bounds in limits.items():
        assert isinstance(bounds, dict)
        values = ", ".join(cpp_num(bounds.get(k, 0.0)) for k in (
            "max_acceleration", "max_deceleration", "max_jerk"))
        out.append(f"p.motion_limits[{cpp_str(str(axis))}] = {{{values}}};")
    out.append(f"p.input_frequency = {int(p['input_frequency'])};")  # type: ignore[call-overload]
    out.append(f"p.deadline_misses_to_inactive = {int(p['deadline_misses_to_inactive'])};")  # type: ignore[call-overload]
    return "\n    ".join(out)


TEMPLATE = r"""// Written by benchmarks/control_loop/extract_adapter.py from {generated}.
// The adapter code below (tables, members, read_state/write_commands/update) is pasted
// verbatim from the generated package; only the class around it is the benchmark's.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "harness.hpp"
#include "publishers.hpp"
#include "ros_fakes.hpp"
#include "{robot}_controller/core.hpp"
// The real message structs (messages.py).
{message_includes}

namespace {robot}_controller
{{
namespace compat
{{
// ros2_compat.hpp's Jazzy branch: get_optional() / bool set_value(), each a try-lock of the
// handle's std::shared_mutex (ros_fakes.hpp models their cost).
inline std::optional<double> read(const bench::StateHandle & interface)
{{
  return interface.get_optional();
}}
inline bool write(bench::CommandHandle & interface, double value)
{{
  return interface.set_value(value);
}}
}}  // namespace compat

namespace bench_adapter
{{
// ---- from src/{robot}_controller.cpp -----------------------------------------------------
{layout}
// -------------------------------------------------------------------------------------------

template <std::size_t N>
std::vector<std::string> to_strings(const std::array<const char *, N> & names)
{{
  return std::vector<std::string>(names.begin(), names.end());
}}

template <class PublisherPtr>
bool heard(const PublisherPtr & publisher)  // as the adapter's
{{
  return publisher && publisher->get_subscription_count() +
                          publisher->get_intra_process_subscription_count() > 0U;
}}

struct Adapter
{{
  std::vector<bench::StateHandle> state_interfaces_;
  std::vector<bench::CommandHandle> command_interfaces_;
{aliases}
  // ---- members, from include/{robot}_controller/{robot}_controller.hpp ---------------------
{members}
  // ---- the benchmark's: publishers, today's RealtimePublishers, the mode -------------------
{publisher_members}
  bench::Publishing publishing_mode_ = bench::Publishing::kNone;
  core::PublishSnapshot per_topic_snapshot_{{}};

  Adapter()
  {{
    // ---- from on_configure() ----
  {sizing}
  {periods}
  }}
  ~Adapter() {{ stop_publishing(); }}
  Adapter(const Adapter &) = delete;
  Adapter & operator=(const Adapter &) = delete;

  /// on_activate()'s part: the topic schedule from `now`, the publisher thread(s) of the mode.
  void start_publishing(bench::Publishing mode, double now)
  {{
    stop_publishing();
    publishing_mode_ = mode;
    schedule_.reset(topic_periods_, rclcpp::Time(now).nanoseconds());
    cycle_ = 0;
    if (mode == bench::Publishing::kPerTopic) {{
{start_per_topic}
    }} else if (mode == bench::Publishing::kHandover) {{
      while (handover_.take() != nullptr) {{
      }}
      publisher_period_ = std::chrono::nanoseconds(bench::pace_ns());  // the controller's period
      publishing_.store(true, std::memory_order_release);
      publisher_thread_ = std::thread([this]() {{ publishing_loop(); }});
    }}
  }}

  void stop_publishing()
  {{
    if (publisher_thread_.joinable()) {{  // as the adapter's stop_publisher()
      {{
        std::lock_guard<std::mutex> lock(publisher_mutex_);
        publishing_.store(false, std::memory_order_release);
      }}
      publisher_wake_.notify_all();
      publisher_thread_.join();
    }}
{stop_per_topic}
  }}

  /// Messages published so far, every topic (the publisher thread's or the RealtimePublishers').
  std::size_t published() const
  {{
    return {published};
  }}

  /// What update() calls: nothing (the bare cycle), today's per-topic publishing, or the
  /// adapter's hand-over.
  void hand_over(const rclcpp::Time & time, const core::State & s, const core::Commands & c)
  {{
    if (publishing_mode_ == bench::Publishing::kHandover) {{
      generated_hand_over(time, s, c);
    }} else if (publishing_mode_ == bench::Publishing::kPerTopic) {{
      per_topic(time, s, c);
    }}
  }}

  /// Today's: the topics due at their rates filled in update(), each through its own
  /// RealtimePublisher (the fill code is the adapter's publish(), rewritten by extract_adapter.py).
  void per_topic(const rclcpp::Time & time, const core::State & s, const core::Commands & c)
  {{
    core::PublishSnapshot & snap = per_topic_snapshot_;
    snap.stamp_ns = time.nanoseconds();
    snap.due = schedule_.due(snap.stamp_ns);
    {carries}
    {per_topic}
  }}

  // ---- methods, from src/{robot}_controller.cpp --------------------------------------------
{read_state}

{write_commands}

{update}

{hand_over}

{subscribed_topics}

{publishing_loop}

{publish}
}};

struct Traits
{{
  using Adapter = bench_adapter::Adapter;
  using Core = core::Core;
  using Config = core::Config;
  using Params = core::Params;
  using Inputs = core::Inputs;
  using Mode = core::Mode;
  static constexpr const char * kName = "{robot}";
  static constexpr bool kHasTwist = {has_twist};
  static constexpr bool kHasReference = {has_reference};
  static constexpr bool kHasHoming = {has_homing};
  static constexpr bool kPostureKinematics = {posture};  // J(q) at the measured legs
  static constexpr bool kSim = core::kSimMode;
  static constexpr std::size_t kHomingPosture = {homing_index};

  /// The service decision the adapter's callbacks take (0 activate, 1 emergency, 2 homing) and
  /// the request bit they set.
  static std::pair<bool, std::uint32_t> decide(int which, const Adapter & a)
  {{
    const core::Mode mode = a.published_mode_.load();
    {safety_load}
    if (which == 0) {{
      return {{core::decide_activate(true, mode{safety_arg}).success, core::kRequestActivate}};
    }}
    if (which == 1) {{
      return {{core::decide_emergency(true, mode{safety_arg}).success, core::kRequestEmergency}};
    }}
    {homing_decide}
  }}

  /// The homing posture is the seed's: two phases (qm, then qf), quintic, wheels locked.
  static bool seed_like_homing()
  {{
    {seed_like}
  }}
  static constexpr std::size_t kNumWheels = core::kNumWheels;
  static constexpr std::size_t kNumJoints = core::kNumJoints;

  static std::vector<std::string> state_names()
  {{
    return {{kStateInterfaces.begin(), kStateInterfaces.end()}};
  }}
  static std::vector<std::string> command_names()
  {{
    return {{kCommandInterfaces.begin(), kCommandInterfaces.end()}};
  }}
  static std::vector<std::string> joint_names()
  {{
    return {{core::kMotorNames.begin() + core::kNumWheels, core::kMotorNames.end()}};
  }}

  static core::Params core_params(const bench::ConfigVariant & v)
  {{
    core::Params p{{}};
    p.input_frequency = p.input_frequency * v.frequency_scale;
    p.deadline_misses_to_inactive =
      static_cast<std::uint32_t>(
        static_cast<double>(p.deadline_misses_to_inactive) * v.misses_scale);
    // What the runtime-configured and the minimal controller have: no supervisor, no twist
    // filter, no joint reference timeout, the twist stale after N input periods.
    {core_variant}
    return p;
  }}

  /// The runtime controller's parameters: config/{robot}_controllers.yaml, plus the URDF facts it
  /// would read from robot_description (joint limits, wheel axis signs; here taken from the
  /// generated core, which has them from the same URDF).
  static generic::Parameters generic_params(const bench::ConfigVariant & v)
  {{
    generic::Parameters p;
    {generic}
    {urdf_facts}
    {generic_homing}
    p.input_frequency =
      static_cast<int>(static_cast<double>(p.input_frequency) * v.frequency_scale);
    p.deadline_misses_to_inactive =
      static_cast<int>(static_cast<double>(p.deadline_misses_to_inactive) * v.misses_scale);
    {generic_variant}
    return p;
  }}
}};
}}  // namespace bench_adapter
}}  // namespace {robot}_controller

void register_{robot}() {{ bench::register_robot<{robot}_controller::bench_adapter::Traits>(); }}
"""


def build(generated: Path, robot: str) -> str:
    pkg = generated / robot / f"{robot}_controller"
    cls = "".join(part.capitalize() for part in robot.split("_")) + "Controller"
    source = (pkg / "src" / f"{robot}_controller.cpp").read_text(encoding="utf-8")
    header = (pkg / "include" / f"{robot}_controller" / f"{robot}_controller.hpp").read_text(
        encoding="utf-8")
    params = controller_parameters(pkg / "config" / f"{robot}_controllers.yaml")

    update = cycle(source, cls)
    hand_over = method(source, cls, "hand_over")
    publish = method(source, cls, "publish")
    pubs = publishers(source)
    if not pubs:
        raise ExtractError("no node->create_publisher<T>(...) in on_configure()")
    posture = "true" if (pkg / "include" / f"{robot}_controller" / "core" /
                         "posture_kinematics.hpp").is_file() else "false"
    has_twist = "twist_buffer_" in update
    has_reference = "reference_buffer_" in update
    robot_hpp = (pkg / "include" / f"{robot}_controller" / "core" / "robot.hpp").read_text(
        encoding="utf-8")
    homing = re.search(r"^inline constexpr std::size_t homing = (\d+);", robot_hpp, re.M)
    has_homing = homing is not None
    has_safety = "published_safety_" in header
    states = string_table(source, "kStateInterfaces")
    system = next((s.split("/")[0] for s in states if s.endswith("/validity_loss")), "Pi3Hat")

    core_variant, generic_variant, urdf, generic_homing = [], [], [], []
    if has_safety:
        core_variant.append("p.safety.enabled = false;")
    if "velocity_lpf" in params:
        core_variant.append("p.lpf_enabled = false;")
    if "safety" in params and "wheels_reference_timeout" in params["safety"]:  # type: ignore[operator]
        core_variant.append("p.wheels_reference_timeout = static_cast<double>("
                            "p.deadline_misses_to_inactive) * (1.0 / p.input_frequency);")
    if params.get("joints"):
        core_variant.append("p.joints_reference_timeout = 1e300;")
    if "wheel_rad" in params:
        core_variant += ["p.wheel_rad = p.wheel_rad * v.wheel_rad_scale;",
                         "p.twist_limit_x = p.twist_limit_x * v.limit_scale;",
                         "p.twist_limit_y = p.twist_limit_y * v.limit_scale;",
                         "p.twist_limit_z = p.twist_limit_z * v.limit_scale;"]
        generic_variant += ["p.wheel_rad = p.wheel_rad * v.wheel_rad_scale;",
                            "p.twist_limit_x = p.twist_limit_x * v.limit_scale;",
                            "p.twist_limit_y = p.twist_limit_y * v.limit_scale;",
                            "p.twist_limit_z = p.twist_limit_z * v.limit_scale;"]
        urdf.append("for (std::size_t i = 0; i < core::kNumWheels; ++i) "
                    "p.wheel_signs[core::kMotorNames[i]] = core::kWheelSigns[i];")
        if params.get("feet_type") in ("omni", "rollers"):
            urdf += wheel_geometry(robot)
        # A wheel's velocity limit: the smaller of the URDF joint's and the motor table's.
        urdf.append("for (std::size_t i = 0; i < core::kNumWheels; ++i) "
                    "p.wheel_velocity_limits[core::kMotorNames[i]] = "
                    "core::kWheelSaturationLimit[i];")
    if has_homing:
        core_variant.append("for (std::size_t k = 0; k < core::kPostures[kHomingPosture]."
                            "segments; ++k) p.postures[kHomingPosture].duration[k] = "
                            "p.postures[kHomingPosture].duration[k] * v.phase_scale;")
        generic_variant.append("for (double & t : p.homing_phases) t = t * v.phase_scale;")
        # The runtime controller's homing_phases / homing_config: the posture's own values.
        generic_homing += [
            "const core::Params cp{};",
            "const core::PostureParams & h = cp.postures[kHomingPosture];",
            "const std::size_t n = core::kPostures[kHomingPosture].segments;",
            "for (std::size_t k = 0; k < n; ++k) p.homing_phases.push_back(h.duration[k]);",
            "for (std::size_t j = 0; j < core::kNumJoints; ++j) "
            "p.homing_config[core::kMotorNames[core::kNumWheels + j]] = "
            "{0.0, n == 2 ? h.target[0][j] : 0.0, h.target[n - 1][j]};"]
    if params.get("joints"):
        urdf.append("for (std::size_t j = 0; j < core::kNumJoints; ++j) "
                    "p.joint_limits[core::kMotorNames[core::kNumWheels + j]] = "
                    "{core::kLowerLimit[j], core::kUpperLimit[j], core::kVelocityLimit[j], "
                    "core::kEffortLimit[j]};")
    if "sim_kp" in params:
        core_variant += ["p.sim_kp = p.sim_kp * v.gain_scale;",
                         "p.sim_kd = p.sim_kd * v.gain_scale;"]
        generic_variant += ["p.sim_kp = p.sim_kp * v.gain_scale;",
                            "p.sim_kd = p.sim_kd * v.gain_scale;"]

    def indent(text: str) -> str:
        return "\n".join(("  " + line) if line.strip() else "" for line in text.splitlines())

    return TEMPLATE.format(
        generated=f"generated/{robot}/{robot}_controller",
        robot=robot,
        layout=layout_block(source),
        members=indent(members(header, cls)),
        read_state=indent(method(source, cls, "read_state")),
        write_commands=indent(method(source, cls, "write_commands")),
        update=indent(update),
        message_includes=message_includes(header),
        aliases=message_aliases(header),
        publisher_members="\n".join(
            f"  std::shared_ptr<bench::Publisher<{ty}>> {key}_publisher_;\n"
            f"  std::unique_ptr<bench::RealtimePublisher<{ty}>> {key}_rt_;"
            for key, ty in pubs),
        sizing=indent(sizing(source)),
        periods=indent(periods(source, params)),
        start_per_topic="\n".join(
            f"      {key}_rt_ = std::make_unique<bench::RealtimePublisher<{ty}>>({key}_publisher_);"
            f"\n      {key}_rt_->msg_ = {key}_msg_;" for key, ty in pubs),
        stop_per_topic="\n".join(f"    {key}_rt_.reset();" for key, _ in pubs),
        published=" +\n           ".join(f"{key}_publisher_->count()" for key, _ in pubs),
        carries=carries(hand_over),
        per_topic=indent(indent(per_topic(publish))).strip(),
        hand_over=indent(hand_over.replace("hand_over(", "generated_hand_over(", 1)),
        subscribed_topics=indent(method(source, cls, "subscribed_topics")),
        publishing_loop=indent(method(source, cls, "publishing_loop")),
        publish=indent(publish),
        has_twist="true" if has_twist else "false",
        has_reference="true" if has_reference else "false",
        has_homing="true" if has_homing else "false",
        posture=posture,
        homing_index=homing.group(1) if homing else "0",
        safety_load="const core::SafetyState safety = a.published_safety_.load();"
        if has_safety else "",
        safety_arg=", safety" if has_safety else "",
        homing_decide=("return {core::decide_posture(true, mode, " + ("safety, " if has_safety
                                                                       else "")
                       + "kHomingPosture).success, core::posture_request(kHomingPosture)};")
        if has_homing else "(void)a;\n    return {false, 0U};",
        generic_homing="\n    ".join(generic_homing),
        seed_like=("const core::PostureShape & s = core::kPostures[kHomingPosture];\n    "
                   "return s.segments == 2 && s.profile == core::Profile::kQuintic && "
                   "s.lock_wheels;") if has_homing else "return false;",
        core_variant="\n    ".join(core_variant),
        generic=generic_parameters(params, system,
                                   update_rate(pkg / "config" / f"{robot}_controllers.yaml")),
        urdf_facts="\n    ".join(urdf),
        generic_variant="\n    ".join(generic_variant),
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generated", type=Path, required=True)
    parser.add_argument("--robot", required=True)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    try:
        text = build(args.generated, args.robot)
    except (ExtractError, OSError, KeyError) as exc:
        print(f"extract_adapter.py: {args.robot}: {exc} — the generated adapter no longer has "
              "the shape this benchmark models; update benchmarks/control_loop/"
              "extract_adapter.py", file=sys.stderr)
        return 1
    args.out.parent.mkdir(parents=True, exist_ok=True)
    if not args.out.exists() or args.out.read_text(encoding="utf-8") != text:
        args.out.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
