"""The prose of a generated controller's README that depends on what the robot has: the state
machine as a Mermaid diagram and the differences from the hand-written omni_controller. Part
of the view stage: each line is decided here, the README template only prints them.
"""

from __future__ import annotations

from generator.model.endpoints import endpoint
from generator.model.features import Features
from generator.model.robot import Robot


def state_diagram(robot: Robot, f: Features) -> str:
    """A Mermaid stateDiagram-v2 of this controller's modes (and safety states)."""
    stop = "emergency_srv"
    if f.twist and robot.command.on_stream_loss == "inactive":
        stop += f"<br/>{robot.command.deadline_misses_to_inactive} twist deadline misses (ik mode)"
    lines = ["stateDiagram-v2", "    [*] --> INACTIVE: on_activate",
             "    INACTIVE --> ACTIVE: activate_srv", f"    ACTIVE --> INACTIVE: {stop}"]
    if f.postures:
        services = ", ".join(p.service for p in robot.postures)
        lines += [f"    INACTIVE --> TRANSITION: {services}",
                  f"    ACTIVE --> TRANSITION: {services}",
                  "    TRANSITION --> ACTIVE: posture reached",
                  "    TRANSITION --> INACTIVE: emergency_srv"]
    if f.safety:
        lines += ["    state safety {", "        NORMAL --> WARNING: warm motor",
                  "        WARNING --> NORMAL: cooled (hysteresis)",
                  "        NORMAL --> CRITICAL", "        WARNING --> CRITICAL",
                  "        CRITICAL --> DAMPING: damping, default_config",
                  "        CRITICAL --> STOPPED: stop",
                  "        DAMPING --> STOPPED: done, emergency_srv",
                  "        STOPPED --> NORMAL: readings recovered", "    }",
                  "    note right of safety: CRITICAL, DAMPING and STOPPED force INACTIVE"]
    return "\n".join(lines)


def differences(f: Features) -> tuple[str, ...]:
    """What this controller does differently from omni_controller, as Markdown list items."""
    out = [
        "- `update()` is real-time safe: fixed indices into the claimed interfaces (checked on "
        "activation), no strings, maps, heap allocation, exceptions or locks shared with the "
        "callbacks; the state topics are handed to one publisher thread as one snapshot per cycle "
        "(omni_controller publishes 5-6 plain messages per cycle from update(), builds a string "
        "and a map look-up per interface access and locks a mutex it shares with the executor).",
        "- Every time is the controller_manager's clock: timeouts and the heartbeat age never "
        "mix it with the node clock.",
        "- Parameters are validated (generate_parameter_library validators and the core's "
        "checks) and tunable at run time; structural ones must match this package.",
    ]
    if f.twist:
        out += [
            "- `input_frequency` is a rate in Hz: the twist deadline is one period "
            "(omni_controller uses the value as milliseconds plus 5).",
            "- Twist limits are validated (>= 0; 0 disables an axis); activation and the end of a "
            "transition start from a zero twist (omni_controller may reuse a stale one).",
        ]
    if f.pose_odometry:
        out.append(f"- `{endpoint('odom_pose').name}` is a nav_msgs/Odometry with the pose "
                   "integrated on SE(2) and covariances from the kinematics"
                   + (f", and the transform is on `{endpoint('odom_tf').name}`" if f.odom_tf
                      else "")
                   + " (publish.odometry: pose; omni_controller publishes the body twist as "
                   "a TwistStamped, which `publish.odometry: twist` keeps).")
    if f.stamped_twist:
        out.append(f"- `{endpoint('twist_stamped').name}` is a geometry_msgs/TwistStamped "
                   "(command.twist_stamped), its stamp's age checked against "
                   "`safety.wheels_reference_timeout` (omni_controller takes a Twist).")
    if f.chainable:
        out.append("- It is a ChainableControllerInterface (command.chainable): a preceding "
                   "controller can command it through its reference interfaces (see Chained "
                   "mode); omni_controller is a plain ControllerInterface.")
    if f.lateral:
        out.append("- The yaw term of the mecanum IK agrees with the physics for every roller "
                   "angle (omni_controller's `lx - ly cot(angle)` is right at 45/135 deg only).")
    if f.postures:
        out += [
            "- Postures are declared once (targets, waypoints, end gains, service) and checked "
            "against the URDF limits; durations must be > 0 (omni_controller commands NaN for a "
            "cycle when one is 0) and are stretched so no joint exceeds its URDF velocity limit; "
            "the trajectory's velocity is commanded as feed-forward (omni_controller sends 0).",
        ]
        if f.twist:
            out.append("- Twist deadline misses never stop a running transition (in "
                       "omni_controller the legs go limp midway).")
    if f.sim and f.joints:
        out += [
            "- In sim, kp_scale and kd_scale scale the PD gains as on the hardware: legs are "
            "passive after a posture that ends with kp_scale 0, and INACTIVE damps them (omni_"
            "controller's sim ignores the scales and applies no torque in INACTIVE).",
            f"- `{endpoint('joints_command').name}` shows the position targets in sim too "
            "(omni_controller "
            "publishes 0, from which ik_controller then seeds its IK).",
        ]
    if f.safety:
        out += [
            "- Safety: `ema_window_samples`, thresholds and durations are validated; "
            "`default_config` targets are read with the parameters, not every cycle; "
            f"`{endpoint('emergency').name}` during DAMPING releases the motors (omni_controller "
            "ignores it).",
        ]
        if f.sim:
            out.append("- No under-voltage trip in sim, where no voltage is measured "
                       "(omni_controller trips because the unclaimed voltage reads 0).")
    if f.telemetry and (f.wheels or not f.performance):
        unclaimed = [x for x, on in (
            ("a wheel's effort command (always 0, the pi3hat plugin's initial value)", f.wheels),
            ("the packet-loss and Pi3Hat system states (no `~/performance`)",
             not f.performance)) if on]
        out.append("- Claims only what its features read or write (see Interfaces claimed): not "
                   f"{' nor '.join(unclaimed)}; omni_controller claims all five commands of "
                   "every motor and every state, published or not.")
    if f.wheel_modes:
        out.append(f"- `{endpoint('wheel_mode').name}` also restarts the twist filter from rest "
                   "(omni_controller "
                   "keeps its state, stale after driving in direct mode); when both requests "
                   "arrive within one cycle, the last one wins.")
    return tuple(out)
