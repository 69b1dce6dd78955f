# A scene that sets every key once (the tests read each value back).
robot:
  urdf: tiny.urdf
object:
  name: plank
  material: {name: pine, mu: 0.45}
  boxes:
    - name: seat
      size_m: [0.4, 0.3, 0.02]
    - name: back
      size_m: [0.02, 0.3, 0.2]
      xyz_m: [-0.21, 0.0, 0.09]
      rpy_rad: [0.0, 0.0, 0.0]
  mass_kg: 2.0
  com_object_m: [-0.01, 0.0, 0.01]
  inertia_com_object_kgm2: [0.02, 0.03, 0.04, 0.001, 0.0, 0.0]
environment:
  gravity_m_s2: [0.0, 0.0, -9.8]
  structures:
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - {name: top, size_m: [1.0, 1.2, 0.05], xyz_m: [0.7, 0.0, -0.125]}
    - name: wall
      material: {name: steel, mu: 0.3}
      boxes:
        - {name: upright, size_m: [0.05, 0.5, 0.3], xyz_m: [1.0, 0.0, 0.05], rpy_rad: [0, 0, 0.1]}
task:
  operations:
    - kind: custom
      label: push
      wrench_tool: {force_N: [1.0, 2.0, 3.0], torque_Nm: [0.1, 0.2, 0.3]}
      T_object_tool: {xyz_m: [0.1, 0.0, 0.01], rpy_rad: [3.141592653589793, 0.0, 0.0]}
      tool_length_m: 0.05
      tool_radius_m: 0.004
    - kind: cut
      label: outline
      wrench_tool: {force_N: [36, 0, 27]}
      tool_length_m: 0.03
      path:
        face: {box: seat, side: +z}
        count: 8
        shape: rectangle
        centre_m: [0.05, 0.0]
        size_m: [0.2, 0.1]
    - kind: cut
      label: zigzag
      wrench_tool: {force_N: [36, 0, 27]}
      path:
        face: {box: seat, side: +z}
        count: 3
        shape: polyline
        points_m: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1]]
        closed: false
    - kind: cut
      label: wave
      wrench_tool: {force_N: [36, 0, 27]}
      path:
        face: {box: seat, side: +z}
        count: 5
        shape: sine
        start_m: [-0.15, 0.0]
        end_m: [0.15, 0.0]
        amplitude_m: 0.03
        periods: 1.5
    - kind: insert
      label: peg
      wrench_tool: {force_N: [0, 0, 16]}
      at: {face: {box: back, side: -x}, point_m: [0.05, 0.02], angle_rad: 0.5}
initial:
  T_world_object: {xyz_m: [0.7, 0.1, 0.01], rpy_rad: [0.0, 0.0, 0.5]}
  arms:
    left: neutral
    right: [0.1, -0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
  gripper_opening_m: {left: 0.02, right: 0.03}
settings:
  stability: {friction_edges: 6}
  sampler: {resolution: fine, seed: 42}
