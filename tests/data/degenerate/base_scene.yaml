# A valid scene the degenerate-input tests (tests/model/degenerate_scene_test.cpp) change one
# value in at a time; see docs/degenerate-inputs.md.
robot: {urdf: ../scene/tiny.urdf}
object:
  material: {name: foam_board, mu: 0.5}
  boxes:
    - size_m: [0.4, 0.2, 0.01]
  mass_kg: 0.2
environment:
  gravity_m_s2: [0.0, 0.0, -9.81]
  structures:
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - {size_m: [1.0, 1.0, 0.1], xyz_m: [0.7, 0.0, -0.05]}
task:
  operations:
    - kind: drill
      wrench_tool: {force_N: [0.0, 0.0, 20.0]}
      at: {face: {side: +z}, point_m: [0.1, 0.05]}
    - kind: cut
      wrench_tool: {force_N: [20.0, 0.0, 40.0]}
      path: {face: {side: +z}, count: 4, shape: sine, start_m: [-0.1, 0.0], end_m: [0.1, 0.0],
             amplitude_m: 0.02, periods: 2}
initial:
  T_world_object: {xyz_m: [0.7, 0.0, 0.005], rpy_rad: [0.0, 0.0, 0.0]}
