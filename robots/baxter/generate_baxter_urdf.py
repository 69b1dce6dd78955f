#!/usr/bin/env python3
"""Writes robots/baxter/baxter.urdf, holdfast's own Baxter model, from the numbers in
shared/reference/baxter_facts.md (section numbers and source ids S1..S10 refer to that file).

Run from anywhere:  python3 robots/baxter/generate_baxter_urdf.py [OUTPUT]
The output is deterministic; the file in the repository is this script's output.
"""

import os

HALF_PI = "1.57079632679"  # the literal the Baxter description files use (§3)
PI = "3.14159265359"

# ---- Gripper configuration (§8): electric parallel gripper, both arms identical ----
FINGER = "extended_narrow"
FINGER_LENGTH = 0.1127
FINGER_WIDTH = 0.01725
FINGER_BLADE_Z = 0.0615            # blade box centre height, extended fingers
SLOT = 1                           # finger slot 1: jaws meet when closed
FINGER_TRAVEL = 0.020833           # per finger, m
TIP = "basic_hard_tip"
TIP_BOX = (0.016, 0.0065, 0.037)
GRIPPER_BASE_Z = 0.025             # hand -> gripper_base
ENDPOINT_Z = FINGER_LENGTH + 0.02  # gripper_base -> <side>_gripper (0.1327)

# ---- Arm joints (§3 / §4; identical for both sides except the mount) ----
# name, parent suffix, child suffix, xyz, rpy, lower, upper, effort, velocity
ARM_JOINTS = [
    ("s0", "arm_mount", "upper_shoulder", "0.055695 0 0.011038", "0 0 0",
     "-1.70167993878", "1.70167993878", "50.0", "1.5"),
    # s1 effort: 50 N·m as in the maintained xacro (S2); the deprecated S1 file says 100 (§3a).
    ("s1", "upper_shoulder", "lower_shoulder", "0.069 0 0.27035", f"-{HALF_PI} 0 0",
     "-2.147", "1.047", "50.0", "1.5"),
    ("e0", "lower_shoulder", "upper_elbow", "0.102 0 0", f"{HALF_PI} 0 {HALF_PI}",
     "-3.05417993878", "3.05417993878", "50.0", "1.5"),
    ("e1", "upper_elbow", "lower_elbow", "0.069 0 0.26242", f"-{HALF_PI} -{HALF_PI} 0",
     "-0.05", "2.618", "50.0", "1.5"),
    ("w0", "lower_elbow", "upper_forearm", "0.10359 0 0", f"{HALF_PI} 0 {HALF_PI}",
     "-3.059", "3.059", "15.0", "4.0"),
    ("w1", "upper_forearm", "lower_forearm", "0.01 0 0.2707", f"-{HALF_PI} -{HALF_PI} 0",
     f"-{HALF_PI}", "2.094", "15.0", "4.0"),
    ("w2", "lower_forearm", "wrist", "0.115975 0 0", f"{HALF_PI} 0 {HALF_PI}",
     "-3.059", "3.059", "15.0", "4.0"),
]

# ---- Link inertials (§5): mass, COM xyz, ixx ixy ixz iyy iyz izz ----
ARM_INERTIALS = {
    "upper_shoulder": ("5.70044", "0.01783 0.00086 0.19127",
                       ("0.04709102262", "0.00012787556", "0.00614870039", "0.03766976455",
                        "0.00078086899", "0.03595988478")),
    "lower_shoulder": ("3.22698", "0.06845 0.00269 -0.00529",
                       ("0.01175209419", "-0.00030096398", "0.00207675762", "0.0278859752",
                        "-0.00018821993", "0.02078749298")),
    "upper_elbow": ("4.31272", "-0.00276 0.00132 0.18086",
                    ("0.02661733557", "0.00029270634", "0.00392189887", "0.02844355207",
                     "0.0010838933", "0.01248008322")),
    "lower_elbow": ("2.07206", "0.02611 0.00159 -0.01117",
                    ("0.00711582686", "0.00036036173", "0.0007459496", "0.01318227876",
                     "-0.00019663418", "0.00926852064")),
    "upper_forearm": ("2.24665", "-0.00168 0.0046 0.13952",
                      ("0.01667742825", "0.00018403705", "0.00018657629", "0.01675457264",
                       "-0.00064732352", "0.0037463115")),
    "lower_forearm": ("1.60979", "0.06041 0.00697 0.006",
                      ("0.00387607152", "-0.00044384784", "-0.00021115038", "0.00700537914",
                       "0.00015348067", "0.0055275524")),
    "wrist": ("0.35093", "0.00198 0.00125 0.01855",
              ("0.00025289155", "0.00000575311", "-0.00000159345", "0.0002688601",
               "-0.00000519818", "0.0003074118")),
    "hand": ("0.19125", "0.01093 0.00042 -0.01532",
             ("0.00017588", "0.00000147073", "0.0000243633", "0.00021166377",
              "0.00000172689", "0.00023745397")),
}
PLACEHOLDER = ("0.0001", "0 0 0", ("1e-08", "0", "0", "1e-08", "0", "1e-08"))

# ---- Arm collision cylinders (§6): length, radius, xyz ----
ARM_COLLISION = {
    "upper_shoulder": ("0.2722", "0.06", "0 0 0.1361"),
    "lower_shoulder": ("0.12", "0.06", "0 0 0"),
    "upper_elbow": ("0.107", "0.06", "0 0 -0.0535"),
    "upper_elbow_visual": ("0.273", "0.06", "0 0 0.1365"),
    "lower_elbow": ("0.10", "0.06", "0 0 0"),
    "upper_forearm": ("0.088", "0.06", "0 0 -0.044"),
    "upper_forearm_visual": ("0.272", "0.06", "0 0 0.136"),
    "lower_forearm": ("0.10", "0.06", "0 0 0"),
    "wrist": ("0.165", "0.06", "0 0 0"),
    "hand": ("0.0464", "0.04", "0 0 -0.0232"),
}


def fmt(x):
    return f"{x:.9g}"


def box_inertia(mass, size):
    """Solid box about its centre, axes along its edges: ixx, iyy, izz."""
    a, b, c = size
    return (mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0,
            mass * (a * a + b * b) / 12.0)


def inertial(mass, com, inertia, indent="    "):
    ixx, ixy, ixz, iyy, iyz, izz = inertia
    return (f'{indent}<inertial>\n'
            f'{indent}  <origin xyz="{com}" rpy="0 0 0"/>\n'
            f'{indent}  <mass value="{mass}"/>\n'
            f'{indent}  <inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" '
            f'izz="{izz}"/>\n'
            f'{indent}</inertial>\n')


def collision(geometry, xyz="0 0 0", rpy="0 0 0", name=None, indent="    "):
    name_attr = f' name="{name}"' if name else ""
    return (f'{indent}<collision{name_attr}>\n'
            f'{indent}  <origin xyz="{xyz}" rpy="{rpy}"/>\n'
            f'{indent}  <geometry>{geometry}</geometry>\n'
            f'{indent}</collision>\n')


def cylinder(length, radius):
    return f'<cylinder length="{length}" radius="{radius}"/>'


def box(size):
    return f'<box size="{" ".join(fmt(s) for s in size)}"/>'


def sphere(radius):
    return f'<sphere radius="{radius}"/>'


def link(name, body=""):
    return f'  <link name="{name}">\n{body}  </link>\n'


def fixed_joint(name, parent, child, xyz, rpy="0 0 0"):
    return (f'  <joint name="{name}" type="fixed">\n'
            f'    <origin xyz="{xyz}" rpy="{rpy}"/>\n'
            f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'  </joint>\n')


def moving_joint(name, kind, parent, child, xyz, rpy, axis, lower, upper, effort, velocity,
                 mimic=None):
    mimic_line = ""
    if mimic:
        mimic_line = f'    <mimic joint="{mimic[0]}" multiplier="{mimic[1]}" offset="0"/>\n'
    return (f'  <joint name="{name}" type="{kind}">\n'
            f'    <origin xyz="{xyz}" rpy="{rpy}"/>\n'
            f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'    <axis xyz="{axis}"/>\n'
            f'    <limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="{velocity}"/>\n'
            f'    <dynamics damping="0.7" friction="0"/>\n'
            f'{mimic_line}'
            f'  </joint>\n')


def gripper(side):
    g = side[0]
    out = []
    base = f"{side}_gripper_base"
    # Gripper base (§8): mass 0.3; collision cylinder L 0.1 r 0.029 along the finger travel (y).
    # The source's inertia (2e-08..3e-08) is a placeholder (§12 caveat 4); here: a solid cylinder
    # of the collision cylinder's size and the source's mass.
    m, r, h = 0.3, 0.029, 0.1
    i_axis = 0.5 * m * r * r
    i_perp = m * (3 * r * r + h * h) / 12.0
    out.append(link(base,
                    inertial("0.3", "0 0 0", (fmt(i_perp), "0", "0", fmt(i_axis), "0", fmt(i_perp)))
                    + collision(cylinder("0.1", "0.029"), rpy=f"-{HALF_PI} {PI} 0")))
    out.append(fixed_joint(f"{side}_gripper_base", f"{side}_hand", base, f"0 0 {fmt(GRIPPER_BASE_Z)}"))
    out.append(link(f"{side}_gripper", inertial(*PLACEHOLDER)))
    out.append(fixed_joint(f"{side}_endpoint", base, f"{side}_gripper", f"0 0 {fmt(ENDPOINT_Z)}"))
    for finger, reflect in (("l", 1), ("r", -1)):
        fname = f"{g}_gripper_{finger}_finger"
        blade_size = (0.01, 0.0135, FINGER_LENGTH)
        blade_xyz = (0.0, reflect * FINGER_WIDTH, FINGER_BLADE_Z)
        knuckle_size = (0.01, FINGER_WIDTH + 0.03275, 0.017)
        knuckle_xyz = (-0.005 * reflect, -0.003 * reflect, 0.0083)  # narrow fingers
        # Finger mass 0.02 (§8); its inertia (0.01, a placeholder) replaced by the blade box's.
        ixx, iyy, izz = box_inertia(0.02, blade_size)
        body = inertial("0.02", " ".join(fmt(v) for v in blade_xyz),
                        (fmt(ixx), "0", "0", fmt(iyy), "0", fmt(izz)))
        body += collision(box(blade_size), " ".join(fmt(v) for v in blade_xyz), name=f"{fname}_blade")
        body += collision(box(knuckle_size), " ".join(fmt(v) for v in knuckle_xyz),
                          name=f"{fname}_knuckle")
        out.append(link(fname, body))
        y = (SLOT - 1) * 0.0095 + 0.011
        if finger == "l":
            out.append(moving_joint(f"{fname}_joint", "prismatic", base, fname,
                                    f"0 {fmt(-y)} 0.02", "0 0 0", "0 1 0",
                                    "0", fmt(FINGER_TRAVEL), "20.0", "5.0"))
        else:
            out.append(moving_joint(f"{fname}_joint", "prismatic", base, fname,
                                    f"0 {fmt(y)} 0.02", "0 0 0", "0 1 0",
                                    fmt(-FINGER_TRAVEL), "0", "20.0", "5.0",
                                    mimic=(f"{g}_gripper_l_finger_joint", "-1")))
        # Tip (inner grasp: g_reflect = reflect): at the finger's end, box-shaped hard tip.
        tip = f"{fname}_tip"
        tip_xyz = (0.0, -0.0045 * reflect, -0.015)
        tip_yaw = PI if reflect == 1 else "0"
        tixx, tiyy, tizz = box_inertia(0.01, TIP_BOX)
        body = inertial("0.01", " ".join(fmt(v) for v in tip_xyz),
                        (fmt(tixx), "0", "0", fmt(tiyy), "0", fmt(tizz)))
        body += collision(box(TIP_BOX), " ".join(fmt(v) for v in tip_xyz), f"0 0 {tip_yaw}",
                          name=f"{tip}_pad")
        out.append(link(tip, body))
        out.append(fixed_joint(f"{tip}_joint", fname, tip,
                               f"0 {fmt(reflect * FINGER_WIDTH)} {fmt(FINGER_LENGTH)}"))
    return "".join(out)


def arm(side):
    sign = "" if side == "left" else "-"
    out = []
    out.append(link(f"{side}_arm_mount", inertial(*PLACEHOLDER)))
    out.append(fixed_joint(f"{side}_torso_arm_mount", "torso", f"{side}_arm_mount",
                           f"0.024645 {sign}0.219645 0.118588", f"0 0 {sign}0.7854"))
    for (jname, parent, child, xyz, rpy, lower, upper, effort, velocity) in ARM_JOINTS:
        mass, com, inertia = ARM_INERTIALS[child]
        body = inertial(mass, com, inertia)
        if child in ARM_COLLISION:
            length, radius, cxyz = ARM_COLLISION[child]
            body += collision(cylinder(length, radius), cxyz)
        out.append(link(f"{side}_{child}", body))
        out.append(moving_joint(f"{side}_{jname}", "revolute", f"{side}_{parent}",
                                f"{side}_{child}", xyz, rpy, "0 0 1", lower, upper, effort,
                                velocity))
    # Massless helper links that carry the long upper-arm and forearm cylinders (§6).
    for helper, parent, xyz in (("upper_elbow_visual", "lower_shoulder", "0.107 0 0"),
                                ("upper_forearm_visual", "lower_elbow", "0.088 0 0")):
        length, radius, cxyz = ARM_COLLISION[helper]
        out.append(link(f"{side}_{helper}",
                        inertial(*PLACEHOLDER) + collision(cylinder(length, radius), cxyz)))
        joint = "e0_fixed" if helper.startswith("upper_elbow") else "w0_fixed"
        out.append(fixed_joint(f"{side}_{joint}", f"{side}_{parent}", f"{side}_{helper}", xyz,
                               f"{HALF_PI} 0 {HALF_PI}"))
    mass, com, inertia = ARM_INERTIALS["hand"]
    length, radius, cxyz = ARM_COLLISION["hand"]
    out.append(link(f"{side}_hand", inertial(mass, com, inertia) +
                    collision(cylinder(length, radius), cxyz)))
    out.append(fixed_joint(f"{side}_hand", f"{side}_wrist", f"{side}_hand", "0 0 0.11355"))
    out.append(gripper(side))
    return "".join(out)


HEADER = f"""<?xml version="1.0"?>
<!--
  holdfast's own model of the Rethink Robotics Baxter with electric parallel grippers.
  GENERATED by robots/baxter/generate_baxter_urdf.py - edit the script, not this file.

  Written from the numbers in shared/reference/baxter_facts.md (sections named below; source
  ids S1..S10 as listed in its section 0). No part of any upstream URDF or xacro is copied.
  * Kinematics: joint origins, axes, position/velocity limits of both arms, torso arm mounts,
    hand offset: facts section 3 and 4 (S1, identical in S2). The mount yaw is the literal 0.7854.
  * Effort limits: section 3/9; s1 uses 50 N·m of the maintained xacro (S2), not 100 (S1), see 3a.
  * Inertials: facts section 5 (S1 = S2) for torso, pedestal, head, screen and every arm link.
  * Arm collision cylinders and the head's two r 0.22 spheres: facts section 6 (S1 = S2).
  * Torso: a box equal to the axis-aligned bounding box of the upstream collision mesh (facts
    section 6 table and section 12 caveat 3; S3): 0.4173 x 0.6707 x 0.9367 m. It contains the
    shoulder links' cylinders.
  * Pedestal: the upstream collision mesh (S3, pedestal_link_collision, 105 vertices) is a
    22-sided column of circumradius 0.1622 m from z = -0.6466 to the torso's bottom at
    z = -0.0615, standing on a wide base from z = -0.6466 down to the floor at z = -0.9242
    (section 7) whose bounding box is x -0.5020..0.4171, y -0.4157..0.4157 (the dimensions read
    from the mesh's vertex list). Here: a cylinder of that radius (the column's circumscribed
    cylinder) and a box of the base's bounding box. The mesh's overall bounding box
    (0.9191 x 0.8314 x 0.8627 m) would put a solid block 0.25 m in front of the column up to
    z = -0.0615, where the forearms pass when the grippers work at table height.
  * Gripper: the electric parallel gripper of facts section 8 (S2 macro, checked against S10),
    the same on both arms: {FINGER} fingers (length {FINGER_LENGTH} m, width {FINGER_WIDTH} m) in
    slot {SLOT}, {TIP} tips, inner grasp. gripper_base {GRIPPER_BASE_Z} m above <side>_hand,
    endpoint frame <side>_gripper {ENDPOINT_Z:.4f} m above gripper_base (0.1577 m beyond the hand).
    Fingers: prismatic, travel {FINGER_TRAVEL} m each (right finger mimics the left, -1); the
    inner tip-face gap goes from -3.0 mm (closed, tips touch) to 38.7 mm (open), section 8.
  * Placeholder inertias of the gripper parts (section 12 caveat 4) are replaced by solid-body
    values of their collision primitives with the source masses; massless frames keep 0.0001 kg
    and 1e-08 kg m^2.
  * Omitted (no mass, no collision, no effect on kinematics of the kept links): cameras, range
    sensors, accelerometers, sonar ring, *_itb and display frames, the 1 mm dummy spheres.
  Robot base frame ("base") = world frame; x forward, y left, z up.
-->
"""


def build():
    out = [HEADER, '<robot name="baxter">\n']
    out.append(link("base"))
    torso_size = (0.1995 + 0.2178, 0.3351 + 0.3356, 0.8752 + 0.0615)
    torso_centre = ((0.1995 - 0.2178) / 2, (0.3351 - 0.3356) / 2, (0.8752 - 0.0615) / 2)
    out.append(link("torso",
                    inertial("35.336455", "0 0 0",
                             ("1.849155", "-0.000354", "-0.154188", "1.662671", "0.003292",
                              "0.802239"))
                    + collision(box(torso_size), " ".join(fmt(v) for v in torso_centre))))
    out.append(fixed_joint("torso_t0", "base", "torso", "0 0 0"))
    # Pedestal (S3 mesh dimensions): base box from the floor to z = -0.6466, column above it.
    base_size = (0.4171 + 0.5020, 0.4157 + 0.4157, 0.9242 - 0.6466)
    base_centre = ((0.4171 - 0.5020) / 2, 0.0, (-0.9242 - 0.6466) / 2)
    column_length = 0.6466 - 0.0615
    column_centre = (0.0, 0.0, (-0.6466 - 0.0615) / 2)
    out.append(link("pedestal",
                    inertial("60.86397744", "0 0 0",
                             ("5.0635929", "0.00103417", "0.80199628", "6.08689388",
                              "0.00105311", "4.96191932"))
                    + collision(box(base_size), " ".join(fmt(v) for v in base_centre),
                                name="base")
                    + collision(cylinder(fmt(column_length), "0.1622"),
                                " ".join(fmt(v) for v in column_centre), name="column")))
    out.append(fixed_joint("pedestal_fixed", "torso", "pedestal", "0 0 0"))
    # Head: pan joint (limits of S2), head and screen masses (section 5), collision = 2 spheres.
    out.append(link("head", inertial("0.547767", "0 0 0",
                                     ("0.004641", "0.000159", "0.000242", "0.003295", "-0.001324",
                                      "0.003415"))))
    out.append(moving_joint("head_pan", "revolute", "torso", "head", "0.06 0 0.686", "0 0 0",
                            "0 0 1", "-1.3963", "1.3963", "50000", "10000"))
    out.append(link("screen", inertial("0.440171", "0 0 0",
                                       ("0.004006", "0.000230", "0.000002", "0.002800",
                                        "0.000029", "0.001509"))))
    out.append(fixed_joint("head_nod", "head", "screen", "0.1227 0 0", f"1.75057 0 {HALF_PI}"))
    for i, y in ((1, "-0.04"), (2, "0.04")):
        out.append(link(f"collision_head_link_{i}",
                        inertial(*PLACEHOLDER) + collision(sphere("0.22"), f"-0.07 {y} 0")))
        out.append(fixed_joint(f"collision_head_{i}", "base", f"collision_head_link_{i}",
                               "0.11 0 0.75"))
    out.append(arm("left"))
    out.append(arm("right"))
    out.append("</robot>\n")
    return "".join(out)


if __name__ == "__main__":
    import sys
    # Optional argument: where to write (tests write to a temporary file and compare).
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "baxter.urdf")
    with open(path, "w") as f:
        f.write(build())
    print(f"wrote {path}")
