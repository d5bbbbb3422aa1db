"""Robot descriptions that look like real CAD exports and vendor URDFs, made here.

* `mecanum_export`: a four-wheel mecanum base as a CAD exporter writes it — plain URDF, every
  wheel a hub mesh (ASCII STL, through package://) and N roller links each with a roller
  mesh (binary STL, a plain relative path), rpy rounded to a few digits, the roller plane
  offset from the wheel joint origin along the spin axis.
* `differential_export`: a two-wheel base with `rpy="-1.57 0 0"` wheel joints (TurtleBot
  style) and cylinder wheels.

Every number the tool must find is known in closed form here (`MecanumExport`), so tests
assert exact values: the roller meshes are barrels whose farthest vertex from the wheel axis
lies on the radial line of the roller (the roller frame's x axis is radial, its tilt a
rotation about that axis), so the wheel radius is |roller origin| + roller radius.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

Triangle = tuple[tuple[float, float, float], ...]


def barrel(radius: float, half_length: float, end_radius: float, n: int = 24) -> list[Triangle]:
    """A closed roller mesh about z: a middle ring of `radius` at z = 0 (one vertex on +x),
    end rings of `end_radius` at z = +-half_length, and flat caps."""
    def ring(r: float, z: float) -> list[tuple[float, float, float]]:
        return [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n), z)
                for k in range(n)]
    low, mid, high = ring(end_radius, -half_length), ring(radius, 0.0), ring(end_radius,
                                                                              half_length)
    out: list[Triangle] = []
    for a, b in ((low, mid), (mid, high)):
        for k in range(n):
            j = (k + 1) % n
            out += [(a[k], a[j], b[k]), (a[j], b[j], b[k])]
    for cap, z in ((low, -half_length), (high, half_length)):
        out += [((0.0, 0.0, z), cap[k], cap[(k + 1) % n]) for k in range(n)]
    return out


def hub(radius: float, width: float, n: int = 24) -> list[Triangle]:
    """A wheel hub about y (the wheel link's spin axis): a short closed cylinder."""
    rim = [(radius * math.cos(2 * math.pi * k / n), radius * math.sin(2 * math.pi * k / n))
           for k in range(n)]
    out: list[Triangle] = []
    for k in range(n):
        (x0, z0), (x1, z1) = rim[k], rim[(k + 1) % n]
        out += [((x0, 0.0, z0), (x1, 0.0, z1), (x0, width, z0)),
                ((x1, 0.0, z1), (x1, width, z1), (x0, width, z0)),
                ((0.0, 0.0, 0.0), (x1, 0.0, z1), (x0, 0.0, z0)),
                ((0.0, width, 0.0), (x0, width, z0), (x1, width, z1))]
    return out


def stl_binary(triangles: list[Triangle]) -> bytes:
    data = bytearray(b"mulinex-gen test roller".ljust(80, b"\0"))
    data += struct.pack("<I", len(triangles))
    for tri in triangles:
        data += struct.pack("<3f", 0.0, 0.0, 0.0)
        for v in tri:
            data += struct.pack("<3f", *v)
        data += b"\0\0"
    return bytes(data)


def stl_ascii(triangles: list[Triangle], name: str = "hub") -> str:
    lines = [f"solid {name}"]
    for tri in triangles:
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += [f"      vertex {v[0]!r} {v[1]!r} {v[2]!r}" for v in tri]
        lines += ["    endloop", "  endfacet"]
    return "\n".join([*lines, f"endsolid {name}", ""])


@dataclass(frozen=True)
class MecanumExport:
    """The numbers of a mecanum_export, in metres and degrees."""

    rollers: int = 8
    roller_centre: float = 0.035  # distance of the roller origins from the spin axis
    roller_radius: float = 0.012  # the barrels' middle ring
    offset: float = 0.043  # roller plane, along the spin axis from the wheel joint origin
    tilt: str = "0.785"  # roller tilt about its radial axis [rad], as written (pi/4 rounded)
    x: float = 0.2
    y: float = 0.1  # wheel joint origins at (+-x, +-y, 0) in base_link
    digits: int = 5  # of the roller origins and azimuths, as exporters round
    mm_meshes: bool = False  # the roller STL in millimetres with scale 0.001
    wheel_rpy: str = "0 0 0"  # of the wheel joints, as written (a rounded yaw tilts the axes)
    legs: bool = False  # each wheel at the end of a one-joint leg <pos>_HFE (about y)
    leg_length: float = 0.15  # from the HFE joint down to the wheel joint

    def origin(self, k: int) -> tuple[float, float, float, float]:
        """(x, y, z, azimuth) of roller k as written in the URDF (rounded)."""
        phi = 2 * math.pi * k / self.rollers
        r = round
        return (r(self.roller_centre * math.cos(phi), self.digits + 1), self.offset,
                r(-self.roller_centre * math.sin(phi), self.digits + 1), r(phi, self.digits))

    @property
    def radius(self) -> float:
        """The outer radius: the farthest roller reaches |origin| + roller radius."""
        return max(math.hypot(o[0], o[2]) for o in map(self.origin, range(self.rollers))) + \
            self.roller_radius

    @property
    def angle(self) -> float:
        """The roller angle the rollers make (the IK's mecanum_angle convention)."""
        return 90.0 + math.degrees(float(self.tilt))


def _inertial(mass: float, ixx: float, iyy: float, izz: float) -> str:
    return (f'<inertial><mass value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" '
            f'iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>')


def _wheel(name: str, e: MecanumExport, side: int, tilt_sign: int) -> str:
    """A wheel joint on the base, its hub link and its roller joints/links."""
    x, y = (e.x if name[1] == "F" else -e.x), side * e.y
    parent, origin, parts = "base_link", f"{x} {y} 0", []
    if e.legs:  # at HFE = 0 the wheel is where it is without legs
        parts.append(f'''  <joint name="{name}_HFE" type="revolute">
    <parent link="base_link"/><child link="{name}_LEG"/>
    <origin xyz="{x} {y} {e.leg_length}" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="5"/>
  </joint>
  <link name="{name}_LEG">{_inertial(0.3, 3e-4, 3e-4, 1e-4)}</link>''')
        parent, origin = f"{name}_LEG", f"0 0 {-e.leg_length}"
    parts += [f'''  <joint name="{name}_WHEEL_JNT" type="continuous">
    <parent link="{parent}"/><child link="{name}_WHEEL"/>
    <origin xyz="{origin}" rpy="{e.wheel_rpy}"/><axis xyz="0 {side} 0"/>
  </joint>
  <link name="{name}_WHEEL">
    <visual><origin xyz="0 {0 if side > 0 else -0.02} 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://fake_description/meshes/hub.stl"/></geometry>
    </visual>
    {_inertial(0.08, 5e-5, 8e-5, 5e-5)}
  </link>''']
    scale = ' scale="0.001 0.001 0.001"' if e.mm_meshes else ""
    mesh = "meshes/roller_mm.stl" if e.mm_meshes else "meshes/roller_1.STL"
    for k in range(e.rollers):
        ox, oy, oz, phi = e.origin(k)
        tilt = e.tilt if tilt_sign > 0 else f"-{e.tilt}"
        parts.append(f'''  <joint name="{name}_rol{k + 1}" type="continuous">
    <parent link="{name}_WHEEL"/><child link="{name}_Roller{k + 1}"/>
    <origin xyz="{ox} {side * oy} {oz}" rpy="{tilt} {phi} 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="{name}_Roller{k + 1}">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="{mesh}"{scale}/></geometry></collision>
    {_inertial(0.006, 8e-7, 8e-7, 2e-7)}
  </link>''')
    return "\n".join(parts)


def mecanum_export(root: Path, e: MecanumExport = MecanumExport(),
                   tilts: dict[str, int] | None = None) -> Path:
    """Write the export under `root` (robot.yaml, urdf/, meshes/) and return robot.yaml.
    `tilts` gives the roller tilt sign per wheel (X pattern at 135 deg: LF, RH +1; LH, RF -1)."""
    signs = {"LF": 1, "LH": -1, "RF": -1, "RH": 1} | (tilts or {})
    package = root / "fake_description"
    (package / "meshes").mkdir(parents=True, exist_ok=True)
    (package / "meshes" / "hub.stl").write_text(stl_ascii(hub(0.03, 0.06)), encoding="ascii")
    urdf_dir = package / "urdf"
    (urdf_dir / "meshes").mkdir(parents=True, exist_ok=True)
    scale = 1000.0 if e.mm_meshes else 1.0
    roller = barrel(e.roller_radius * scale, 0.01 * scale, 0.002 * scale)
    name = "roller_mm.stl" if e.mm_meshes else "roller_1.STL"
    (urdf_dir / "meshes" / name).write_bytes(stl_binary(roller))
    wheels = "\n".join(_wheel(n, e, 1 if n[0] == "L" else -1, signs[n])
                       for n in ("LF", "LH", "RF", "RH"))
    (urdf_dir / "car.urdf").write_text(f'''<?xml version="1.0"?>
<!-- exported from CAD: plain URDF, meshes, rounded numbers -->
<robot name="car">
  <link name="base_link">
    {_inertial(1.3, 4e-3, 9e-3, 1.2e-2)}
  </link>
{wheels}
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
  </joint>
</robot>
''', encoding="utf-8")
    description = root / "robot.yaml"
    description.write_text(MECANUM_YAML, encoding="utf-8")
    return description


MECANUM_YAML = """schema_version: 1
name: car
hardware: {profile: mock}
urdf:
  file: fake_description/urdf/car.urdf
  packages: {fake_description: fake_description}
wheels:
  drive: mecanum
  joints: {LF: LF_WHEEL_JNT, LH: LH_WHEEL_JNT, RF: RF_WHEEL_JNT, RH: RH_WHEEL_JNT}
"""


def differential_export(root: Path, rpy: str = "-1.57 0 0", suffix: str = ".urdf",
                        rear_radius: float | None = None) -> Path:
    """A TurtleBot-style base: wheel joints rotated by `rpy` (axis z), cylinder wheels of
    radius 0.033 at y = +-0.08, base_footprint below base_link; with `rear_radius` a second
    wheel a side at x = -0.1 of that radius, its centre higher or lower so that every wheel
    touches the ground at z = -0.010."""
    (root / "urdf").mkdir(parents=True, exist_ok=True)
    wheels = []
    spots = [("", 0.0, 0.033)] + ([("rear_", -0.1, rear_radius)] if rear_radius else [])
    for (prefix, x, r), (side, y) in [(s, t) for s in spots
                                      for t in (("left", 0.08), ("right", -0.08))]:
        wheels.append(f'''  <joint name="{prefix}wheel_{side}_joint" type="continuous">
    <parent link="base_link"/><child link="{prefix}wheel_{side}_link"/>
    <origin xyz="{x} {y} {round(r - 0.010, 9)}" rpy="{rpy}"/><axis xyz="0 0 1"/>
  </joint>
  <link name="{prefix}wheel_{side}_link">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="{r}"/></geometry></collision>
    {_inertial(0.028, 1.1e-5, 1.1e-5, 2.1e-5)}
  </link>''')
    joined = "\n".join(wheels)
    (root / "urdf" / f"base{suffix}").write_text(f'''<?xml version="1.0"?>
<robot name="base">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    {_inertial(0.8, 2e-3, 2e-3, 2e-3)}
  </link>
{joined}
</robot>
''', encoding="utf-8")
    rear = bool(rear_radius)
    left = "wheel_left_joint" + (", rear_wheel_left_joint" if rear else "")
    right = "wheel_right_joint" + (", rear_wheel_right_joint" if rear else "")
    description = root / "robot.yaml"
    description.write_text(f"""schema_version: 1
name: base
hardware: {{profile: mock}}
urdf:
  file: urdf/base{suffix}
wheels:
  drive: differential
  joints: {{LEFT: [{left}], RIGHT: [{right}]}}
  twist_limits: {{x: 0.22, y: 0.0, z: 2.84}}
""", encoding="utf-8")
    return description


@dataclass(frozen=True)
class OmniExport:
    """An omni base as a CAD exporter writes it: N wheels around the centre, every number of
    the URDF rounded to `digits` decimals (yaws 2.094 for 120 deg), the wheels hub meshes
    (ASCII STL, about the wheel link's y axis) with `rollers` modelled rollers each (passive
    joints whose axes lie in the wheel plane, tangent to the wheel: omni rollers) or none."""

    angles: tuple[float, ...] = (0.0, 120.0, 240.0)  # wheel directions from the centre [deg]
    distance: float = 0.2  # of the wheel joint origins from the centre [m]
    hub_radius: float = 0.04  # the hub mesh (the radius without modelled rollers)
    hub_radii: tuple[float, ...] = ()  # per wheel instead (each its own mesh), no rollers
    legs: bool = False  # each wheel below a leg joint leg<i>_joint
    leg_axis: str = "1 0 0"  # of the leg joints, in the wheel's frame (the spin axis is y)
    leg_length: float = 0.1  # from the leg joint down to the wheel joint
    rollers: int = 0
    roller_centre: float = 0.04  # distance of the roller origins from the spin axis
    roller_radius: float = 0.01
    digits: int = 3

    def joint(self, i: int) -> tuple[float, float, float]:
        """(x, y, yaw) of wheel i's joint origin as written: the yaw turns the link's y axis
        (the joint axis) outward."""
        t = math.radians(self.angles[i])
        r = round
        return (r(self.distance * math.cos(t), self.digits),
                r(self.distance * math.sin(t), self.digits), r(t - math.pi / 2, self.digits))

    def roller(self, k: int) -> tuple[float, float, float]:
        """(x, z, pitch) of roller k in its wheel link as written: its axis (the pitched z)
        tangent to the wheel, in the wheel plane."""
        phi = 2 * math.pi * k / self.rollers
        r = round
        return (r(self.roller_centre * math.cos(phi), self.digits),
                r(-self.roller_centre * math.sin(phi), self.digits), r(phi, self.digits))

    def wheel_radius(self, i: int) -> float:
        return self.hub_radii[i] if self.hub_radii else self.radius

    @property
    def radius(self) -> float:
        """The mean wheel radius (every wheel's, unless hub_radii differ)."""
        if self.hub_radii:
            return sum(self.hub_radii) / len(self.hub_radii)
        if not self.rollers:
            return self.hub_radius
        return max(math.hypot(x, z) for x, z, _ in map(self.roller, range(self.rollers))) + \
            self.roller_radius

    def row(self, i: int, radius: float) -> tuple[float, float, float]:
        """Wheel i's no-slip row (d . (v + w x p)) / r from the rounded numbers: the axis a =
        (-sin yaw, cos yaw), a positive rate drives the base along d = (a_y, -a_x)."""
        x, y, yaw = self.joint(i)
        d = (math.cos(yaw), math.sin(yaw))
        return (d[0] / radius, d[1] / radius, (d[1] * x - d[0] * y) / radius)


def omni_export(root: Path, e: OmniExport = OmniExport()) -> Path:
    """Write the export under `root` (robot.yaml, urdf/, meshes/) and return robot.yaml."""
    (root / "meshes").mkdir(parents=True, exist_ok=True)
    (root / "meshes" / "hub.stl").write_text(stl_ascii(hub(e.hub_radius, 0.02)),
                                             encoding="ascii")
    for i, r in enumerate(e.hub_radii):
        (root / "meshes" / f"hub{i + 1}.stl").write_text(stl_ascii(hub(r, 0.02)),
                                                         encoding="ascii")
    (root / "urdf").mkdir(parents=True, exist_ok=True)
    parts, names = [], []
    for i in range(len(e.angles)):
        x, y, yaw = e.joint(i)
        name = f"wheel{i + 1}"
        names.append(name)
        mesh = f"hub{i + 1}.stl" if e.hub_radii else "hub.stl"
        parent, origin, rpy = "base_link", f"{x} {y} 0", f"0 0 {yaw}"
        if e.legs:  # at leg<i>_joint = 0 the wheel is where it is without legs
            parts.append(f'''  <joint name="leg{i + 1}_joint" type="revolute">
    <parent link="base_link"/><child link="leg{i + 1}_link"/>
    <origin xyz="{x} {y} {e.leg_length}" rpy="0 0 {yaw}"/><axis xyz="{e.leg_axis}"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="5"/>
  </joint>
  <link name="leg{i + 1}_link">{_inertial(0.2, 2e-4, 2e-4, 1e-4)}</link>''')
            parent, origin, rpy = f"leg{i + 1}_link", f"0 0 {-e.leg_length}", "0 0 0"
        parts.append(f'''  <joint name="{name}_joint" type="continuous">
    <parent link="{parent}"/><child link="{name}_link"/>
    <origin xyz="{origin}" rpy="{rpy}"/><axis xyz="0 1 0"/>
  </joint>
  <link name="{name}_link">
    <visual><origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><mesh filename="../meshes/{mesh}"/></geometry></visual>
    {_inertial(0.1, 4e-5, 8e-5, 4e-5)}
  </link>''')
        for k in range(e.rollers):
            rx, rz, pitch = e.roller(k)
            parts.append(f'''  <joint name="{name}_roller{k + 1}_joint" type="continuous">
    <parent link="{name}_link"/><child link="{name}_roller{k + 1}"/>
    <origin xyz="{rx} 0 {rz}" rpy="0 {pitch} 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="{name}_roller{k + 1}">
    <collision><geometry><cylinder length="0.012" radius="{e.roller_radius}"/></geometry>
    </collision>
    {_inertial(0.005, 2e-7, 2e-7, 2e-7)}
  </link>''')
    joined = "\n".join(parts)
    (root / "urdf" / "omni.urdf").write_text(f'''<?xml version="1.0"?>
<!-- exported from CAD: plain URDF, meshes, numbers rounded to {e.digits} decimals -->
<robot name="omni">
  <link name="base_link">
    {_inertial(2.0, 2e-2, 2e-2, 4e-2)}
  </link>
{joined}
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
  </joint>
</robot>
''', encoding="utf-8")
    joints = ", ".join(f"W{i + 1}: {n}_joint" for i, n in enumerate(names))
    legs = [f"leg{i + 1}_joint" for i in range(len(names))] if e.legs else []
    posture = f"""  kinematics: posture
joints: [{", ".join(legs)}]
postures:
  crouch:
    duration: 2.0
    joints: {{{", ".join(f"{j}: 0.3" for j in legs)}}}
""" if legs else ""
    description = root / "robot.yaml"
    description.write_text(f"""schema_version: 1
name: omni
hardware: {{profile: mock}}
urdf:
  file: urdf/omni.urdf
wheels:
  drive: omni
  joints: {{{joints}}}
{posture}""", encoding="utf-8")
    return description
