# A task no candidate can hold: a drill on a block resting on a table with a 1000 N m drag torque
# about the drill's axis. Friction under the block's weight and the grippers' 20 N limits resist a
# fraction of a newton-metre, so the operation is impossible (`holdfast plan` exits 1 with
# operation_impossible, naming operation 2 and its best margin). The first operation is easy.
robot:
  urdf: ../../../robots/baxter/baxter.urdf

object:
  name: block
  material: {name: wood, mu: 0.5}
  boxes:
    - name: block
      size_m: [0.10, 0.10, 0.05]
  mass_kg: 0.3

environment:
  structures:
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - {name: top, size_m: [0.40, 0.60, 0.05], xyz_m: [0.70, 0.0, -0.125]}

task:
  operations:
    - kind: drill
      label: easy hole
      wrench_tool: {force_N: [0.0, 0.0, 5.0]}
      tool_length_m: 0.02
      tool_radius_m: 0.004
      at: {face: {side: +z}, point_m: [0.0, 0.0]}
    - kind: drill
      label: hopeless hole
      wrench_tool: {force_N: [0.0, 0.0, 20.0], torque_Nm: [0.0, 0.0, 1000.0]}
      tool_length_m: 0.02
      tool_radius_m: 0.004
      at: {face: {side: +z}, point_m: [0.02, 0.02]}

initial:
  T_world_object: {xyz_m: [0.70, 0.0, -0.075]}
  arms: {left: neutral, right: neutral}

settings:
  stability: {friction_edges: 8}
  sampler: {resolution: coarse, seed: 1}
