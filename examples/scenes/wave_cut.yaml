# Task 4 of the paper: 20 cuts along a wave on a board that bridges a U-shaped structure.
# Format: docs/scene-format.md. World frame = Baxter's base frame (z up, x forward).
robot:
  urdf: ../../robots/baxter/baxter.urdf

# A foam board like the paper's: 0.60 x 0.30 x 0.01 m. Mass 0.22 kg is our assumption
# (about 125 kg/m^3, foam core with paper faces); mu 0.5 assumed for its paper face.
object:
  name: board
  material: {name: foam_board, mu: 0.5}
  boxes:
    - name: board
      size_m: [0.60, 0.30, 0.01]
  mass_kg: 0.22

environment:
  structures:
    # The table, top at z = -0.10 m.
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - name: top
          size_m: [0.75, 1.40, 0.05]   # x from 0.45 m: clear of Baxter's pedestal (front at 0.417 m)
          xyz_m: [0.825, 0.0, -0.125]
    # The U: a base plate and two 0.08 m walls whose tops (z = 0.0) are 0.44 m apart along y;
    # the board bridges the gap, so a blade can pass through it between the walls.
    - name: u_support
      material: {name: plywood, mu: 0.4}
      boxes:
        - name: base
          size_m: [0.30, 0.56, 0.02]
          xyz_m: [0.70, 0.0, -0.09]
        - name: left_wall
          size_m: [0.30, 0.06, 0.08]
          xyz_m: [0.70, 0.25, -0.04]
        - name: right_wall
          size_m: [0.30, 0.06, 0.08]
          xyz_m: [0.70, -0.25, -0.04]

task:
  operations:
    # Two periods of a sine of amplitude 4 cm along the board's long axis (u), from u = -0.22
    # to u = +0.22 m, split into 20 cuts evenly by arc length. Cutting force 45 N (the paper's
    # maximum), pushed mostly into the board: 40.31 N (sqrt(45^2 - 20^2)) into it (tool z) and 20 N of drag along
    # the cut (tool x) (20^2 + 40.31^2 = 45^2).
    - kind: cut
      label: wave
      wrench_tool: {force_N: [20.0, 0.0, 40.311288741492746]}
      tool_length_m: 0.03
      tool_radius_m: 0.001
      path:
        face: {side: +z}
        count: 20
        shape: sine
        start_m: [-0.22, 0.0]
        end_m: [0.22, 0.0]
        amplitude_m: 0.04
        periods: 2

initial:
  # Across the U: long axis along world y, resting on both wall tops (z = 0.0).
  T_world_object: {xyz_m: [0.70, 0.0, 0.005], rpy_rad: [0.0, 0.0, 1.5707963267948966]}
  arms: {left: neutral, right: neutral}

settings:
  stability: {friction_edges: 8}
  sampler: {resolution: medium, seed: 1}
