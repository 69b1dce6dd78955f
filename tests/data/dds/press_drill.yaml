# DDS tests (tests/dds/): a small task on rectangle_cut's board and table.
# Format: docs/scene-format.md. World frame = Baxter's base frame (z up, x forward).
robot:
  urdf: ../../../robots/baxter/baxter.urdf

# A foam board like the paper's: 0.50 x 0.40 x 0.01 m. Mass 0.25 kg is our assumption
# (about 125 kg/m^3, foam core with paper faces); mu 0.5 assumed for its paper face.
object:
  name: board
  material: {name: foam_board, mu: 0.5}
  boxes:
    - name: board
      size_m: [0.50, 0.40, 0.01]
  mass_kg: 0.25

environment:
  structures:
    # A table whose top is at z = -0.10 m, in front of the robot.
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - name: top
          size_m: [0.75, 1.40, 0.05]   # x from 0.45 m: clear of Baxter's pedestal (front at 0.417 m)
          xyz_m: [0.825, 0.0, -0.125]

task:
  operations:
    # Two holes drilled straight down (5 N) into the board: the table alone resists them, so the
    # planner finds a plan quickly (the DDS tests need a small real plan, not a hard one).
    - kind: drill
      label: hole
      wrench_tool: {force_N: [0, 0, 5]}
      tool_length_m: 0.02
      tool_radius_m: 0.003
      at: {face: {side: +z}, point_m: [0.05, 0.05]}
    - kind: drill
      label: hole
      wrench_tool: {force_N: [0, 0, 5]}
      tool_length_m: 0.02
      tool_radius_m: 0.003
      at: {face: {side: +z}, point_m: [-0.05, 0.05]}

initial:
  # Lying flat on the table, its bottom face at the table top (z = -0.10 m).
  T_world_object: {xyz_m: [0.70, 0.0, -0.095], rpy_rad: [0.0, 0.0, 0.0]}
  arms: {left: neutral, right: neutral}

settings:
  stability: {friction_edges: 8}
  sampler: {resolution: medium, seed: 1}
