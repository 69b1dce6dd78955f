# The stool task (Task 2 of the paper: cut four legs, drill four holes, insert four legs; 28
# operations) on a narrow stand instead of the paper's table and L-shaped structure: the board
# overhangs the stand on both sides. Not one of the paper's four scenes: it plans in under a
# second (the paper's stool scene takes 16-45 s, see README), so the main command plans,
# verifies and draws it. Format: docs/scene-format.md. World frame = Baxter's base frame
# (z up, x forward).
robot:
  urdf: ../../robots/baxter/baxter.urdf

# A foam board like the paper's: 0.50 x 0.40 x 0.01 m. Mass 0.25 kg is our assumption
# (about 125 kg/m^3, foam core with paper faces); mu 0.5 assumed for its paper face.
# The object stays one rigid body throughout: the legs cut off it are not removed from its
# mass model (a leg is 4% of the board's area).
object:
  name: stool_board
  material: {name: foam_board, mu: 0.5}
  boxes:
    - name: board
      size_m: [0.50, 0.40, 0.01]
  mass_kg: 0.25

environment:
  # A narrow stand (0.30 x 0.20 m, top at z = 0) instead of the stool's table and L-support: the
  # 0.40 m side of the board overhangs it on BOTH sides, so a left and a right grasp on
  # opposite edges hold the board together (a two-arm carry; issue 6, duallift brief).
  structures:
    - name: stand
      material: {name: plywood, mu: 0.4}
      boxes:
        - name: top
          size_m: [0.30, 0.20, 0.30]
          xyz_m: [0.67, 0.0, -0.15]

task:
  # On the board's top face, u runs along its 0.50 m side and v along its 0.40 m side.
  # Legs: four 0.04 x 0.14 m strips cut out of the v = -0.20 edge. Each leg's outline is one
  # open cut (up one long side, across, down the other: 0.14 + 0.04 + 0.14 = 0.32 m), split
  # into 5 cuts of 0.064 m: 4 legs x 5 = the paper's 20 cuts.
  # Cutting force 45 N (the paper's maximum): tool x is the cutting direction, tool z points into
  # the board. A blade in foam board is pushed mostly into the board: 40.31 N (sqrt(45^2 - 20^2)) into it and
  # 20 N of drag along the cut (20^2 + 40.31^2 = 45^2).
  operations:
    - kind: cut
      label: leg 1 cut
      wrench_tool: {force_N: [20.0, 0.0, 40.311288741492746]}
      tool_length_m: 0.03   # the blade reaches 2 cm past the board's far face
      tool_radius_m: 0.001
      path:
        face: {side: +z}
        count: 5
        shape: polyline
        points_m: [[-0.21, -0.20], [-0.21, -0.06], [-0.17, -0.06], [-0.17, -0.20]]
    - kind: cut
      label: leg 2 cut
      wrench_tool: {force_N: [20.0, 0.0, 40.311288741492746]}
      tool_length_m: 0.03
      tool_radius_m: 0.001
      path:
        face: {side: +z}
        count: 5
        shape: polyline
        points_m: [[-0.09, -0.20], [-0.09, -0.06], [-0.05, -0.06], [-0.05, -0.20]]
    - kind: cut
      label: leg 3 cut
      wrench_tool: {force_N: [20.0, 0.0, 40.311288741492746]}
      tool_length_m: 0.03
      tool_radius_m: 0.001
      path:
        face: {side: +z}
        count: 5
        shape: polyline
        points_m: [[0.05, -0.20], [0.05, -0.06], [0.09, -0.06], [0.09, -0.20]]
    - kind: cut
      label: leg 4 cut
      wrench_tool: {force_N: [20.0, 0.0, 40.311288741492746]}
      tool_length_m: 0.03
      tool_radius_m: 0.001
      path:
        face: {side: +z}
        count: 5
        shape: polyline
        points_m: [[0.17, -0.20], [0.17, -0.06], [0.21, -0.06], [0.21, -0.20]]
    # Four holes through the seat (the part left after the legs), near its corners. Drilling
    # force 20 N along the drill's axis (tool +z, into the board) plus 0.2 N m of drag torque
    # about that axis (our estimate for a small bit in foam).
    - kind: drill
      label: hole 1
      wrench_tool: {force_N: [0.0, 0.0, 20.0], torque_Nm: [0.0, 0.0, 0.2]}
      tool_length_m: 0.04   # the bit goes through the board and 3 cm beyond
      tool_radius_m: 0.004
      at: {face: {side: +z}, point_m: [-0.18, 0.0]}
    - kind: drill
      label: hole 2
      wrench_tool: {force_N: [0.0, 0.0, 20.0], torque_Nm: [0.0, 0.0, 0.2]}
      tool_length_m: 0.04
      tool_radius_m: 0.004
      at: {face: {side: +z}, point_m: [0.18, 0.0]}
    - kind: drill
      label: hole 3
      wrench_tool: {force_N: [0.0, 0.0, 20.0], torque_Nm: [0.0, 0.0, 0.2]}
      tool_length_m: 0.04
      tool_radius_m: 0.004
      at: {face: {side: +z}, point_m: [0.18, 0.15]}
    - kind: drill
      label: hole 4
      wrench_tool: {force_N: [0.0, 0.0, 20.0], torque_Nm: [0.0, 0.0, 0.2]}
      tool_length_m: 0.04
      tool_radius_m: 0.004
      at: {face: {side: +z}, point_m: [-0.18, 0.15]}
    # The four legs pushed into the holes from the top: 16 N along the leg (tool +z, into the
    # board), the paper's maximum inserting force. A leg passes through the board and 1 cm on.
    - kind: insert
      label: leg 1 insert
      wrench_tool: {force_N: [0.0, 0.0, 16.0]}
      tool_length_m: 0.02
      tool_radius_m: 0.02
      at: {face: {side: +z}, point_m: [-0.18, 0.0]}
    - kind: insert
      label: leg 2 insert
      wrench_tool: {force_N: [0.0, 0.0, 16.0]}
      tool_length_m: 0.02
      tool_radius_m: 0.02
      at: {face: {side: +z}, point_m: [0.18, 0.0]}
    - kind: insert
      label: leg 3 insert
      wrench_tool: {force_N: [0.0, 0.0, 16.0]}
      tool_length_m: 0.02
      tool_radius_m: 0.02
      at: {face: {side: +z}, point_m: [0.18, 0.15]}
    - kind: insert
      label: leg 4 insert
      wrench_tool: {force_N: [0.0, 0.0, 16.0]}
      tool_length_m: 0.02
      tool_radius_m: 0.02
      at: {face: {side: +z}, point_m: [-0.18, 0.15]}

initial:
  # Flat on the stand, long side along world x.
  T_world_object: {xyz_m: [0.65, 0.0, 0.005], rpy_rad: [0.0, 0.0, 0.0]}
  arms: {left: neutral, right: neutral}

settings:
  stability: {friction_edges: 8}
  sampler: {resolution: medium, seed: 1}
