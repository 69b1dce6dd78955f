# verify tests (tests/apps/verify_test.cpp): rectangle_cut's board overhanging the table's +x edge
# (x = 1.20 m) by 0.10 m, a 40 N push down on the overhang 0.08 m beyond the edge. With a
# fingertip pressing 0.35 m inside the edge (overhang_plan.json) the margin is about 2.3.
robot:
  urdf: ../../../robots/baxter/baxter.urdf

object:
  name: board
  material: {name: foam_board, mu: 0.5}
  boxes:
    - name: board
      size_m: [0.50, 0.40, 0.01]
  mass_kg: 0.25

environment:
  structures:
    - name: table
      material: {name: wood, mu: 0.4}
      boxes:
        - name: top
          size_m: [0.75, 1.40, 0.05]
          xyz_m: [0.825, 0.0, -0.125]

task:
  operations:
    - kind: custom
      label: push down
      wrench_tool: {force_N: [0.0, 0.0, 40.0]}
      T_object_tool: {xyz_m: [0.23, 0.0, 0.005], rpy_rad: [3.141592653589793, 0.0, 0.0]}

initial:
  T_world_object: {xyz_m: [1.05, 0.0, -0.095], rpy_rad: [0.0, 0.0, 0.0]}
