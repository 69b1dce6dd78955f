# Task 1 of the paper: 20 cuts around a rectangle on a board lying on a flat table.
# Format: docs/scene-format.md. World frame = Baxter's base frame (z up, x forward).
robot:
  urdf: ../../robots/baxter/baxter.urdf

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
    # One continuous cut around a 0.30 x 0.20 m rectangle centred on the board's top face,
    # split into 20 cuts of 0.05 m. Cutting force 45 N (the paper's maximum): tool x is the
    # cutting direction, tool z points into the board. A blade in foam board is pushed mostly into the board:
    # 40.31 N (sqrt(45^2 - 20^2)) into it and 20 N of drag along the cut (20^2 + 40.31^2 = 45^2).
    - kind: cut
      label: rectangle
      wrench_tool: {force_N: [20.0, 0.0, 40.311288741492746], torque_Nm: [0.0, 0.0, 0.0]}
      tool_length_m: 0.03   # the blade reaches 3 cm below the top face: 2 cm past the board
      tool_radius_m: 0.001
      path:
        face: {side: +z}
        count: 20
        shape: rectangle
        centre_m: [0.0, 0.0]
        size_m: [0.30, 0.20]

initial:
  # Lying flat on the table, its bottom face at the table top (z = -0.10 m).
  T_world_object: {xyz_m: [0.70, 0.0, -0.095], rpy_rad: [0.0, 0.0, 0.0]}
  arms: {left: neutral, right: neutral}

settings:
  stability: {friction_edges: 8}
  sampler: {resolution: medium, seed: 1}
