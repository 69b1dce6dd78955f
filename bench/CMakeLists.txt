# Google Benchmark programs. Speed targets are reported, never asserted in tests.
find_package(benchmark REQUIRED CONFIG)

# Containment graph, FindStableConfigs (naive vs containment), operation graph search, baseline,
# on the synthetic board of tests/plan/synthetic_board.hpp; the containment graph on sampled
# example scenes at 20,000 candidates.
add_executable(holdfast_bench_graph graph_bench.cpp)
target_link_libraries(holdfast_bench_graph PRIVATE holdfast::plan benchmark::benchmark)
target_include_directories(holdfast_bench_graph PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(holdfast_bench_graph PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# IK on the project's Baxter: success rate on 1,000 random reachable targets per arm, median time
# per solve; plus the arm fast path and whole-tree FK.
add_executable(holdfast_bench_ik ik_bench.cpp)
target_link_libraries(holdfast_bench_ik PRIVATE holdfast::model benchmark::benchmark)
target_compile_definitions(holdfast_bench_ik PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The execution check's physics core: wall time, rhs evaluations and steps per simulated second
# on the hand-statics cases; CVODE against Simbody's CPodes and RungeKuttaMerson.
add_executable(holdfast_bench_execute execute_bench.cpp)
target_link_libraries(holdfast_bench_execute PRIVATE holdfast::execute benchmark::benchmark)
target_include_directories(holdfast_bench_execute PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# DDS: ExecutionState stream throughput and one-way latency between two processes on loopback
# (a plain program, it forks a subscriber). Run it inside tests/dds/netns.sh.
add_executable(holdfast_bench_dds dds_bench.cpp)
target_link_libraries(holdfast_bench_dds PRIVATE holdfast::dds)

# Collision: full-robot checks per second against the stool scene at random in-limit arm
# configurations; FK update vs FCL query; min_distance; building the scene model.
add_executable(holdfast_bench_collision collision_bench.cpp)
target_link_libraries(holdfast_bench_collision PRIVATE holdfast::model benchmark::benchmark)
target_compile_definitions(holdfast_bench_collision PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Stability check (Eq. 2): verdict-only for 4/8/16 contacts (k = 8), margin LP, min-norm forces.
add_executable(holdfast_bench_stability stability_bench.cpp)
target_link_libraries(holdfast_bench_stability PRIVATE holdfast::plan benchmark::benchmark)

# Candidate sampling on the four example scenes at the three resolutions: candidates per second
# and the share of time in IK, collision and torque checks.
add_executable(holdfast_bench_sampler sampler_bench.cpp)
target_link_libraries(holdfast_bench_sampler PRIVATE holdfast::plan benchmark::benchmark)
target_compile_definitions(holdfast_bench_sampler PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Measured agreement (issue 10): QP verdict vs simulated verdict on >= 200 (candidate, operation)
# pairs of the four example scenes, stratified by margin; agreement rates and wall time per pair.
add_executable(holdfast_bench_agreement agreement_bench.cpp)
target_link_libraries(holdfast_bench_agreement PRIVATE holdfast::execute)
target_compile_definitions(holdfast_bench_agreement PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Arm motion planning (RRTConnect + collision model + timing) on the stool scene: planning time
# and success rate over 20 random collision-free start/goal pairs per arm.
add_executable(holdfast_bench_arm_motion arm_motion_bench.cpp)
target_link_libraries(holdfast_bench_arm_motion PRIVATE holdfast::plan benchmark::benchmark)
target_compile_definitions(holdfast_bench_arm_motion PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Verifying whole plans (issue 10): wall time per plan, rhs evaluations and steps per simulated
# second; CVODE vs Simbody's integrators on one plan (a plain program: see the file).
add_executable(holdfast_bench_verify verify_bench.cpp)
target_link_libraries(holdfast_bench_verify PRIVATE holdfast::execute)

# The whole planner (plan_task: sampling, operation graph, search, motions) on the four example
# tasks at the fine (~1172) size: total time and the per-stage split (issue 6: <= 2 s per task).
add_executable(holdfast_bench_plan plan_bench.cpp)
target_link_libraries(holdfast_bench_plan PRIVATE holdfast::plan benchmark::benchmark)
target_compile_definitions(holdfast_bench_plan PRIVATE HOLDFAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
