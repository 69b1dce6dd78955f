# holdfast::model — robot, object, environment, task and scene models; kinematics, IK, collision.
# Owns Eigen (public), yaml-cpp, urdfdom and FCL (private).
holdfast_module(NAME model
  SOURCES
    src/input_error.cpp
    src/output_file.cpp
    src/version.cpp
    src/object.cpp
    src/environment.cpp
    src/task.cpp
    src/scene_loader.cpp
    src/robot_model.cpp
    src/kinematics.cpp
    src/inverse_kinematics.cpp
    src/collision.cpp
    src/scene_collision.cpp
  PUBLIC
    Eigen3::Eigen
  PRIVATE
    yaml-cpp urdfdom::urdfdom_model fcl
)
target_compile_definitions(holdfast_model PRIVATE HOLDFAST_VERSION="${PROJECT_VERSION}")
