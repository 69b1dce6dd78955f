# Invalid on purpose (negative mass, line 6): the check-scene command test expects exit code 2.
robot: {urdf: tiny.urdf}
object:
  material: {name: foam_board, mu: 0.5}
  boxes: [{size_m: [0.4, 0.2, 0.01]}]
  mass_kg: -1.5
environment:
  structures:
    - name: table
      material: {name: wood, mu: 0.4}
      boxes: [{size_m: [1.0, 1.0, 0.1], xyz_m: [0.7, 0.0, -0.05]}]
task:
  operations:
    - kind: drill
      wrench_tool: {force_N: [0, 0, 20]}
      at: {face: {side: +z}, point_m: [0.0, 0.0]}
initial:
  T_world_object: {xyz_m: [0.7, 0.0, 0.005]}
