# Task 3 of the paper: chair assembly on a flat table. 4 drills, 4 peg inserts, 4 leg inserts,
# 4 drills, 4 peg inserts: 20 operations, in that order.
# Format: docs/scene-format.md. World frame = Baxter's base frame (z up, x forward).
robot:
  urdf: ../../robots/baxter/baxter.urdf

# The chair seat: a 0.40 x 0.40 x 0.03 m foam-board panel (the paper's forces were measured on
# foam board). Mass 0.5 kg is our assumption (about 100 kg/m^3); mu 0.5 assumed.
# The object stays one rigid body: pegs and legs added to it do not change its mass model.
object:
  name: seat
  material: {name: foam_board, mu: 0.5}
  boxes:
    - name: seat
      size_m: [0.40, 0.40, 0.03]
  mass_kg: 0.5

environment:
  structures:
    # A flat table, top at z = -0.10 m.
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - name: top
          size_m: [0.75, 1.40, 0.05]   # x from 0.45 m: clear of Baxter's pedestal (front at 0.417 m)
          xyz_m: [0.825, 0.0, -0.125]

task:
  # Bottom face (-z): u = +x, v = -y of the seat. Back edge face (-x): u = -y, v = +z.
  # Drilling: 20 N along the drill (tool +z, into the seat) and 0.2 N m drag torque about it.
  # Inserting (pegs and legs): 16 N along the insert direction. Forces are the paper's maxima.
  operations:
    # 1-4: leg holes in the seat's underside, near the corners (blind, 2 cm deep).
    - {kind: drill, label: leg hole 1, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [0.15, 0.15]}}
    - {kind: drill, label: leg hole 2, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [-0.15, 0.15]}}
    - {kind: drill, label: leg hole 3, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [-0.15, -0.15]}}
    - {kind: drill, label: leg hole 4, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [0.15, -0.15]}}
    # 5-8: a dowel peg pushed into each leg hole.
    - {kind: insert, label: leg peg 1, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [0.15, 0.15]}}
    - {kind: insert, label: leg peg 2, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [-0.15, 0.15]}}
    - {kind: insert, label: leg peg 3, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [-0.15, -0.15]}}
    - {kind: insert, label: leg peg 4, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.02, tool_radius_m: 0.004, at: {face: {side: -z}, point_m: [0.15, -0.15]}}
    # 9-12: a leg pushed onto each peg (the leg's end is 4 cm across; it stops at the face).
    - {kind: insert, label: leg 1, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.0, tool_radius_m: 0.02, at: {face: {side: -z}, point_m: [0.15, 0.15]}}
    - {kind: insert, label: leg 2, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.0, tool_radius_m: 0.02, at: {face: {side: -z}, point_m: [-0.15, 0.15]}}
    - {kind: insert, label: leg 3, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.0, tool_radius_m: 0.02, at: {face: {side: -z}, point_m: [-0.15, -0.15]}}
    - {kind: insert, label: leg 4, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.0, tool_radius_m: 0.02, at: {face: {side: -z}, point_m: [0.15, -0.15]}}
    # 13-16: holes for the backrest in the seat's back edge (horizontal, 3 cm deep).
    - {kind: drill, label: back hole 1, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [-0.15, 0.0]}}
    - {kind: drill, label: back hole 2, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [-0.05, 0.0]}}
    - {kind: drill, label: back hole 3, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [0.05, 0.0]}}
    - {kind: drill, label: back hole 4, wrench_tool: {force_N: [0, 0, 20], torque_Nm: [0, 0, 0.2]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [0.15, 0.0]}}
    # 17-20: the backrest's pegs pushed into those holes.
    - {kind: insert, label: back peg 1, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [-0.15, 0.0]}}
    - {kind: insert, label: back peg 2, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [-0.05, 0.0]}}
    - {kind: insert, label: back peg 3, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [0.05, 0.0]}}
    - {kind: insert, label: back peg 4, wrench_tool: {force_N: [0, 0, 16]},
       tool_length_m: 0.03, tool_radius_m: 0.004, at: {face: {side: -x}, point_m: [0.15, 0.0]}}

initial:
  # Flat on the table, underside up (turned over about x), as one lays a seat out to drill its
  # underside. Turning a flat 0.40 m board over on a bare table is beyond the planner's
  # transfers (one pinch at an overhang cannot lift it; see the README's Status).
  T_world_object: {xyz_m: [0.70, 0.0, -0.085], rpy_rad: [3.141592653589793, 0.0, 0.0]}
  arms: {left: neutral, right: neutral}

settings:
  stability: {friction_edges: 8}
  sampler: {resolution: medium, seed: 1}
