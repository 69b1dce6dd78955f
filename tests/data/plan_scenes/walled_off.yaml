# Issue 6, "a scene where a change is impossible": the only places where the operation can be
# done are inside a roofed cage the object cannot be carried into, and against an open stop block
# on a side table, where it can.
#
# The operation (a drill on the block's top face with a 100 N side load) can be resisted only by
# a wall the block leans against: 100 N is far beyond friction under the block's weight and the
# grippers' 20 N limits. Inside the cage the block fits between the two long walls, and the drill
# reaches its top face through a 4 cm slot in the roof - but the 12 cm block cannot pass through
# the slot and the cage is closed on every side, so no gripper can carry it in. The cage is listed
# first, so its candidates come first in Q_s and the search picks them first; each configuration
# change into the cage fails and its link is removed (Alg. 1 lines 7-9) until the search picks the
# stop block on the side table. The cage floor ends at the walls' outer faces, so nothing can lean
# on the cage from outside.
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
    # A low stop along the side table's far edge, longer than the table (y 0.05-0.55 m), so the
    # block can lean on it while overhanging the table's side edges.
    - name: stop
      material: {name: plywood, mu: 0.4}
      boxes:
        - {name: block, size_m: [0.02, 0.50, 0.08], xyz_m: [0.84, 0.30, -0.06]}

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
  sampler: {resolution: medium, seed: 1}
