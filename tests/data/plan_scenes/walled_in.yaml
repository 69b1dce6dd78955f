# walled_off.yaml without the stop block: the only places where the side-loaded drill can be
# done are inside the roofed cage, which the block cannot be carried into. Every configuration
# change into the cage fails, its link is removed (Alg. 1 lines 7-9), and when none is left the
# planner stops with no_feasible_sequence and a message listing the changes that failed.
robot:
  urdf: ../../../robots/baxter/baxter.urdf

object:
  name: block
  material: {name: wood, mu: 0.5}
  boxes:
    - name: block
      size_m: [0.12, 0.12, 0.02]
  mass_kg: 0.3

environment:
  structures:
    # Interior x 0.64-0.76 m (exactly the block's width: inside, it touches both long walls, so
    # the side load is resisted whichever way it is turned), y -0.33..-0.07 m, floor at
    # z = -0.10 m; roof from z = 0.02 m with a slot at x 0.68-0.72 m along its whole length.
    - name: cage
      material: {name: plywood, mu: 0.4}
      boxes:
        - {name: floor, size_m: [0.16, 0.30, 0.05], xyz_m: [0.70, -0.20, -0.125]}
        - {name: wall_front, size_m: [0.02, 0.30, 0.12], xyz_m: [0.63, -0.20, -0.04]}
        - {name: wall_back, size_m: [0.02, 0.30, 0.12], xyz_m: [0.77, -0.20, -0.04]}
        - {name: wall_right, size_m: [0.12, 0.02, 0.12], xyz_m: [0.70, -0.34, -0.04]}
        - {name: wall_left, size_m: [0.12, 0.02, 0.12], xyz_m: [0.70, -0.06, -0.04]}
        - {name: roof_front, size_m: [0.06, 0.30, 0.02], xyz_m: [0.65, -0.20, 0.03]}
        - {name: roof_back, size_m: [0.06, 0.30, 0.02], xyz_m: [0.75, -0.20, 0.03]}
    # The side table, top at z = -0.10 m, x 0.55-0.85 m, y 0.15-0.36 m. The block starts on it
    # overhanging its left (+y) edge by 6 cm, where a gripper can pinch its 2 cm thickness.
    - name: side_table
      material: {name: wood, mu: 0.4}
      boxes:
        - {name: top, size_m: [0.30, 0.21, 0.05], xyz_m: [0.70, 0.255, -0.125]}

task:
  operations:
    - kind: drill
      label: side-loaded hole
      wrench_tool: {force_N: [100.0, 0.0, 20.0]}
      tool_length_m: 0.01   # stops inside the 2 cm block
      tool_radius_m: 0.004
      at: {face: {side: +z}, point_m: [0.0, 0.0]}

initial:
  T_world_object: {xyz_m: [0.65, 0.36, -0.09]}
  arms: {left: neutral, right: neutral}

settings:
  stability: {friction_edges: 8}
  sampler: {resolution: coarse, seed: 1}
