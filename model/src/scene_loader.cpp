#include "holdfast/model/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "holdfast/model/input_error.hpp"

namespace holdfast {

std::string_view to_string(SamplerResolution resolution) {
  switch (resolution) {
    case SamplerResolution::coarse: return "coarse";
    case SamplerResolution::medium: return "medium";
    case SamplerResolution::fine: return "fine";
  }
  return "?";
}

std::optional<SamplerResolution> sampler_resolution_from_string(std::string_view text) {
  for (SamplerResolution r :
       {SamplerResolution::coarse, SamplerResolution::medium, SamplerResolution::fine}) {
    if (text == to_string(r)) return r;
  }
  return std::nullopt;
}

std::string_view to_string(FrictionModel model) {
  switch (model) {
    case FrictionModel::corners: return "corners";
    case FrictionModel::patch: return "patch";
    case FrictionModel::twist: return "twist";
    case FrictionModel::pressure: return "pressure";
  }
  return "?";
}

std::optional<FrictionModel> friction_model_from_string(std::string_view text) {
  for (FrictionModel m : {FrictionModel::corners, FrictionModel::patch, FrictionModel::twist,
                          FrictionModel::pressure}) {
    if (text == to_string(m)) return m;
  }
  return std::nullopt;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Reading YAML with messages that name the file, the dotted key, the line and the value.

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "an undefined value";
  }
}

std::string index_key(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const YAML::Node& at,
                         const std::string& message) const {
    throw InputError(file_, key, message, line_of(at));
  }
  [[noreturn]] void fail_line(const std::string& key, int line, const std::string& message) const {
    throw InputError(file_, key, message, line);
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, node, "expected a number, got " + describe(node));
    const std::string& text = node.Scalar();
    double value = 0.0;
    if (!YAML::convert<double>::decode(node, value)) {
      fail(key, node, "expected a number, got " + describe(node));
    }
    if (!std::isfinite(value)) {
      fail(key, node, "expected a finite number, got '" + text + "'");
    }
    // Larger magnitudes overflow the products made of them (mass times gravity, size cubed):
    // no physical scene in SI units needs them (docs/degenerate-inputs.md).
    if (std::abs(value) > kMaxMagnitude) {
      fail(key, node, "expected a number of magnitude at most 1e100, got '" + text + "'");
    }
    return value;
  }
  static constexpr double kMaxMagnitude = 1e100;
  double positive(const YAML::Node& node, const std::string& key) const {
    const double value = number(node, key);
    if (!(value > 0.0)) fail(key, node, "must be > 0, got " + describe(node));
    return value;
  }
  double non_negative(const YAML::Node& node, const std::string& key) const {
    const double value = number(node, key);
    if (!(value >= 0.0)) fail(key, node, "must be >= 0, got " + describe(node));
    return value;
  }
  long long integer(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, node, "expected an integer, got " + describe(node));
    long long value = 0;
    if (!YAML::convert<long long>::decode(node, value)) {
      fail(key, node, "expected an integer, got " + describe(node));
    }
    return value;
  }
  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, node, "expected a text, got " + describe(node));
    return node.Scalar();
  }
  bool boolean(const YAML::Node& node, const std::string& key) const {
    bool value = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
      fail(key, node, "expected true or false, got " + describe(node));
    }
    return value;
  }
  // A list of exactly n numbers.
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
      const std::string seen =
          node.IsSequence() ? "a list of " + std::to_string(node.size()) : describe(node);
      fail(key, node, "expected a list of " + std::to_string(N) + " numbers, got " + seen);
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = number(node[i], index_key(key, i));
    return v;
  }
  void require_list(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) fail(key, node, "expected a list, got " + describe(node));
  }

 private:
  std::string file_;
};

// A YAML map whose keys are checked against the allowed ones as soon as it is opened.
class Map {
 public:
  Map(const Reader& reader, const YAML::Node& node, std::string key,
      std::initializer_list<const char*> allowed)
      : reader_(reader), node_(node), key_(std::move(key)) {
    if (!node.IsMap()) {
      reader.fail(key_.empty() ? "(top level)" : key_, node, "expected a map, got " + describe(node));
    }
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : "";
      if (std::find_if(allowed.begin(), allowed.end(),
                       [&](const char* a) { return name == a; }) == allowed.end()) {
        std::string expected;
        for (const char* a : allowed) expected += (expected.empty() ? "" : ", ") + std::string(a);
        reader.fail(child(name), entry.first,
                    "unknown key " + describe(entry.first) + " (expected one of: " + expected + ")");
      }
      if (!seen.insert(name).second) {
        reader.fail(child(name), entry.first, "duplicate key '" + name + "'");
      }
    }
  }

  std::string child(const std::string& name) const { return key_.empty() ? name : key_ + "." + name; }
  bool has(const char* name) const { return node_[name].IsDefined(); }
  YAML::Node get(const char* name) const {
    const YAML::Node value = node_[name];
    if (!value.IsDefined()) {
      reader_.fail(child(name), node_, "missing required key '" + std::string(name) + "'");
    }
    return value;
  }
  YAML::Node opt(const char* name) const { return node_[name]; }
  const YAML::Node& node() const { return node_; }
  const std::string& key() const { return key_; }

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string key_;
};

// ---------------------------------------------------------------------------------------------
// Pieces of the format.

Pose read_pose(const Reader& r, const YAML::Node& node, const std::string& key, bool xyz_required) {
  const Map map(r, node, key, {"xyz_m", "rpy_rad"});
  const Eigen::Vector3d xyz = xyz_required || map.has("xyz_m")
                                  ? r.vector<3>(map.get("xyz_m"), map.child("xyz_m"))
                                  : Eigen::Vector3d::Zero();
  const Eigen::Vector3d rpy =
      map.has("rpy_rad") ? r.vector<3>(map.get("rpy_rad"), map.child("rpy_rad"))
                         : Eigen::Vector3d::Zero();
  return pose_from_xyz_rpy(xyz, rpy);
}

Material read_material(const Reader& r, const YAML::Node& node, const std::string& key) {
  const Map map(r, node, key, {"name", "mu"});
  Material material;
  material.name = r.string(map.get("name"), map.child("name"));
  material.mu = r.non_negative(map.get("mu"), map.child("mu"));
  return material;
}

std::vector<PlacedShape> read_boxes(const Reader& r, const YAML::Node& node,
                                    const std::string& key) {
  r.require_list(node, key);
  if (node.size() == 0) r.fail(key, node, "expected at least one box, got an empty list");
  std::vector<PlacedShape> boxes;
  std::set<std::string> names;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string box_key = index_key(key, i);
    const Map map(r, node[i], box_key, {"name", "size_m", "xyz_m", "rpy_rad"});
    PlacedShape placed;
    placed.name = map.has("name") ? r.string(map.get("name"), map.child("name"))
                                  : "box" + std::to_string(i);
    if (!names.insert(placed.name).second) {
      r.fail(map.child("name"), map.get("name"), "duplicate box name '" + placed.name + "'");
    }
    const YAML::Node size_node = map.get("size_m");
    BoxShape box;
    box.size_m = r.vector<3>(size_node, map.child("size_m"));
    for (int k = 0; k < 3; ++k) {
      if (!(box.size_m[k] > 0.0)) {
        r.fail(index_key(map.child("size_m"), k), size_node[k],
               "a box size must be > 0, got " + describe(size_node[k]));
      }
    }
    placed.shape = box;
    const Eigen::Vector3d xyz = map.has("xyz_m") ? r.vector<3>(map.get("xyz_m"), map.child("xyz_m"))
                                                 : Eigen::Vector3d::Zero();
    const Eigen::Vector3d rpy = map.has("rpy_rad")
                                    ? r.vector<3>(map.get("rpy_rad"), map.child("rpy_rad"))
                                    : Eigen::Vector3d::Zero();
    placed.T_parent_shape = pose_from_xyz_rpy(xyz, rpy);
    boxes.push_back(std::move(placed));
  }
  return boxes;
}

ObjectModel read_object_unchecked(const Reader& r, const YAML::Node& node) {
  const Map map(r, node, "object",
                {"name", "material", "boxes", "mass_kg", "density_kg_m3", "com_object_m",
                 "inertia_com_object_kgm2"});
  const std::string name = map.has("name") ? r.string(map.get("name"), map.child("name")) : "object";
  const Material material = read_material(r, map.get("material"), map.child("material"));
  std::vector<PlacedShape> boxes = read_boxes(r, map.get("boxes"), map.child("boxes"));

  const bool has_mass = map.has("mass_kg");
  const bool has_density = map.has("density_kg_m3");
  const bool has_com = map.has("com_object_m");
  const bool has_inertia = map.has("inertia_com_object_kgm2");
  if (has_mass && has_density) {
    r.fail(map.child("density_kg_m3"), map.get("density_kg_m3"),
           "give either mass_kg or density_kg_m3, not both");
  }
  if (!has_mass && !has_density) {
    r.fail(map.child("mass_kg"), map.node(), "missing required key: give mass_kg or density_kg_m3");
  }
  if (has_com != has_inertia || ((has_com || has_inertia) && !has_mass)) {
    const char* given = has_com ? "com_object_m" : "inertia_com_object_kgm2";
    r.fail(map.child(given), map.get(given),
           "explicit mass properties need all of mass_kg, com_object_m and "
           "inertia_com_object_kgm2");
  }
  if (has_density) {
    const double density = r.positive(map.get("density_kg_m3"), map.child("density_kg_m3"));
    return ObjectModel::from_density(name, std::move(boxes), density, material);
  }
  const double mass_kg = r.positive(map.get("mass_kg"), map.child("mass_kg"));
  if (!has_com) return ObjectModel::from_mass(name, std::move(boxes), mass_kg, material);

  MassProperties mass;
  mass.mass_kg = mass_kg;
  mass.com_object_m = r.vector<3>(map.get("com_object_m"), map.child("com_object_m"));
  const YAML::Node inertia_node = map.get("inertia_com_object_kgm2");
  const std::string inertia_key = map.child("inertia_com_object_kgm2");
  const Eigen::Matrix<double, 6, 1> i6 = r.vector<6>(inertia_node, inertia_key);
  Eigen::Matrix3d I;
  I << i6[0], i6[3], i6[4],  //
      i6[3], i6[1], i6[5],   //
      i6[4], i6[5], i6[2];
  const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const bool triangle = principal[0] + principal[1] >= principal[2] * (1.0 - 1e-9);
  if (!(principal[0] > 0.0) || !triangle) {
    r.fail(inertia_key, inertia_node,
           "not a physical inertia: principal moments " + format_number(principal[0]) + ", " +
               format_number(principal[1]) + ", " + format_number(principal[2]) +
               " kg m^2 must be > 0 and each at most the sum of the other two");
  }
  mass.inertia_com_object_kgm2 = I;
  return ObjectModel(name, std::move(boxes), mass, material);
}

// The object, with its derived mass properties checked: sizes and densities that are each
// finite can still give a volume that underflows to 0 (three sizes of 1e-150 m) or a mass or
// inertia that overflows (density 1e100 kg/m^3 of a 1e10 m box); ObjectModel then throws
// std::invalid_argument, which is bad input here, not a programming error.
ObjectModel read_object(const Reader& r, const YAML::Node& node) {
  std::optional<ObjectModel> object;
  try {
    object.emplace(read_object_unchecked(r, node));
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    r.fail("object", node, std::string("the boxes and mass give no usable mass properties: ") +
                               e.what());
  }
  const MassProperties& m = object->mass_properties();
  const double volume_m3 = object->volume_m3();
  if (!(volume_m3 > 0.0) || !std::isfinite(volume_m3)) {
    r.fail("object.boxes", node["boxes"],
           "the boxes' total volume must be > 0 and finite, got " + format_number(volume_m3) +
               " m^3");
  }
  if (!std::isfinite(m.mass_kg) || !m.com_object_m.allFinite() ||
      !m.inertia_com_object_kgm2.allFinite()) {
    r.fail("object", node,
           "the mass properties overflow: mass " + format_number(m.mass_kg) +
               " kg, inertia diagonal " + format_number(m.inertia_com_object_kgm2(0, 0)) + ", " +
               format_number(m.inertia_com_object_kgm2(1, 1)) + ", " +
               format_number(m.inertia_com_object_kgm2(2, 2)) + " kg m^2");
  }
  return std::move(*object);
}

EnvironmentModel read_environment(const Reader& r, const YAML::Node& node) {
  const Map map(r, node, "environment", {"gravity_m_s2", "structures"});
  const Eigen::Vector3d gravity =
      map.has("gravity_m_s2") ? r.vector<3>(map.get("gravity_m_s2"), map.child("gravity_m_s2"))
                              : EnvironmentModel::default_gravity_world_m_s2();
  const YAML::Node list = map.get("structures");
  const std::string list_key = map.child("structures");
  r.require_list(list, list_key);
  if (list.size() == 0) r.fail(list_key, list, "expected at least one structure, got an empty list");
  std::vector<Structure> structures;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Map s(r, list[i], index_key(list_key, i), {"name", "material", "boxes"});
    Structure structure;
    structure.name = r.string(s.get("name"), s.child("name"));
    if (!names.insert(structure.name).second) {
      r.fail(s.child("name"), s.get("name"), "duplicate structure name '" + structure.name + "'");
    }
    structure.material = read_material(r, s.get("material"), s.child("material"));
    structure.boxes = read_boxes(r, s.get("boxes"), s.child("boxes"));
    structures.push_back(std::move(structure));
  }
  return EnvironmentModel(std::move(structures), gravity);
}

const BoxFace& read_face(const Reader& r, const ObjectModel& object, const YAML::Node& node,
                         const std::string& key) {
  const Map map(r, node, key, {"box", "side"});
  std::size_t box = 0;
  if (map.has("box")) {
    const std::string box_name = r.string(map.get("box"), map.child("box"));
    box = object.box_index(box_name);
    if (box == object.boxes().size()) {
      std::string names;
      for (const PlacedShape& b : object.boxes()) names += (names.empty() ? "" : ", ") + b.name;
      r.fail(map.child("box"), map.get("box"),
             "no object box is called '" + box_name + "' (boxes: " + names + ")");
    }
  } else if (object.boxes().size() != 1) {
    r.fail(map.child("box"), node, "missing required key 'box' (the object has " +
                                       std::to_string(object.boxes().size()) + " boxes)");
  }
  const YAML::Node side_node = map.get("side");
  BoxSide side = BoxSide::pos_z;
  if (!side_node.IsScalar() || !box_side_from_string(side_node.Scalar(), side)) {
    r.fail(map.child("side"), side_node,
           "expected one of +x, -x, +y, -y, +z, -z, got " + describe(side_node));
  }
  return object.face(box, side);
}

void require_on_face(const Reader& r, const BoxFace& face, const Eigen::Vector2d& uv,
                     const std::string& key, const YAML::Node& at, const std::string& what) {
  if (!face.contains(uv, 1e-9)) {
    r.fail(key, at,
           what + " (" + format_number(uv.x()) + ", " + format_number(uv.y()) +
               ") m lies off the face, whose half extents are (" +
               format_number(face.half_extents_m.x()) + ", " +
               format_number(face.half_extents_m.y()) + ") m");
  }
}

FacePath read_path_shape(const Reader& r, const Map& path) {
  const YAML::Node shape_node = path.get("shape");
  const std::string shape = r.string(shape_node, path.child("shape"));
  auto forbid_others = [&](std::initializer_list<const char*> own) {
    for (const char* k : {"points_m", "closed", "centre_m", "size_m", "angle_rad", "start_m",
                          "end_m", "amplitude_m", "periods"}) {
      const bool is_own = std::find_if(own.begin(), own.end(), [&](const char* o) {
                            return std::string(o) == k;
                          }) != own.end();
      if (!is_own && path.has(k)) {
        r.fail(path.child(k), path.get(k),
               "key '" + std::string(k) + "' does not apply to shape '" + shape + "'");
      }
    }
  };
  if (shape == "polyline") {
    forbid_others({"points_m", "closed"});
    const YAML::Node points = path.get("points_m");
    const std::string points_key = path.child("points_m");
    r.require_list(points, points_key);
    if (points.size() < 2) {
      r.fail(points_key, points,
             "a polyline needs at least 2 points, got " + std::to_string(points.size()));
    }
    std::vector<Eigen::Vector2d> uv;
    for (std::size_t i = 0; i < points.size(); ++i) {
      uv.push_back(r.vector<2>(points[i], index_key(points_key, i)));
      if (i > 0 && (uv[i] - uv[i - 1]).norm() <= 0.0) {
        r.fail(index_key(points_key, i), points[i], "repeats the previous point");
      }
    }
    const bool closed = path.has("closed") && r.boolean(path.get("closed"), path.child("closed"));
    if (closed && (uv.front() - uv.back()).norm() <= 0.0) {
      r.fail(path.child("closed"), path.get("closed"),
             "a closed polyline must not repeat its first point at the end");
    }
    return polyline_path(std::move(uv), closed);
  }
  if (shape == "rectangle") {
    forbid_others({"centre_m", "size_m", "angle_rad"});
    const Eigen::Vector2d centre = r.vector<2>(path.get("centre_m"), path.child("centre_m"));
    const YAML::Node size_node = path.get("size_m");
    const Eigen::Vector2d size = r.vector<2>(size_node, path.child("size_m"));
    for (int k = 0; k < 2; ++k) {
      if (!(size[k] > 0.0)) {
        r.fail(index_key(path.child("size_m"), k), size_node[k],
               "must be > 0, got " + describe(size_node[k]));
      }
    }
    const double angle =
        path.has("angle_rad") ? r.number(path.get("angle_rad"), path.child("angle_rad")) : 0.0;
    return rectangle_path(centre, size, angle);
  }
  if (shape == "sine") {
    forbid_others({"start_m", "end_m", "amplitude_m", "periods"});
    const Eigen::Vector2d start = r.vector<2>(path.get("start_m"), path.child("start_m"));
    const YAML::Node end_node = path.get("end_m");
    const Eigen::Vector2d end = r.vector<2>(end_node, path.child("end_m"));
    if ((end - start).norm() <= 0.0) r.fail(path.child("end_m"), end_node, "must differ from start_m");
    const double amplitude = r.number(path.get("amplitude_m"), path.child("amplitude_m"));
    const YAML::Node periods_node = path.get("periods");
    const double periods = r.positive(periods_node, path.child("periods"));
    // 256 path pieces per period: a cap keeps the path's memory bounded (and the piece count
    // inside an int; 1e12 periods was undefined behaviour and then an out-of-memory abort).
    if (periods > 1000.0) {
      r.fail(path.child("periods"), periods_node,
             "must be at most 1000, got " + describe(periods_node));
    }
    return sine_path(start, end, amplitude, periods);
  }
  r.fail(path.child("shape"), shape_node,
         "unknown path shape " + describe(shape_node) + " (expected polyline, rectangle or sine)");
}

void read_operations(const Reader& r, const ObjectModel& object, const YAML::Node& node,
                     const std::string& key, TaskModel& task) {
  r.require_list(node, key);
  if (node.size() == 0) r.fail(key, node, "expected at least one operation, got an empty list");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string op_key = index_key(key, i);
    const Map map(r, node[i], op_key,
                  {"kind", "label", "wrench_tool", "tool_length_m", "tool_radius_m",
                   "T_object_tool", "at", "path"});
    OperationTemplate tmpl;
    const YAML::Node kind_node = map.get("kind");
    const std::optional<OperationKind> kind =
        operation_kind_from_string(r.string(kind_node, map.child("kind")));
    if (!kind) {
      r.fail(map.child("kind"), kind_node,
             "unknown operation kind " + describe(kind_node) +
                 " (expected drill, cut, insert or custom)");
    }
    tmpl.kind = *kind;
    tmpl.label = map.has("label") ? r.string(map.get("label"), map.child("label"))
                                  : std::string(to_string(*kind)) + " " + std::to_string(i + 1);
    const Map wrench(r, map.get("wrench_tool"), map.child("wrench_tool"), {"force_N", "torque_Nm"});
    tmpl.wrench_tool.force_N = r.vector<3>(wrench.get("force_N"), wrench.child("force_N"));
    tmpl.wrench_tool.torque_Nm =
        wrench.has("torque_Nm") ? r.vector<3>(wrench.get("torque_Nm"), wrench.child("torque_Nm"))
                                : Eigen::Vector3d::Zero();
    tmpl.tool_length_m = map.has("tool_length_m")
                             ? r.non_negative(map.get("tool_length_m"), map.child("tool_length_m"))
                             : 0.0;
    tmpl.tool_radius_m = map.has("tool_radius_m")
                             ? r.non_negative(map.get("tool_radius_m"), map.child("tool_radius_m"))
                             : 0.0;

    const int placements = static_cast<int>(map.has("T_object_tool")) +
                           static_cast<int>(map.has("at")) + static_cast<int>(map.has("path"));
    if (placements != 1) {
      r.fail(op_key, node[i],
             "give exactly one of T_object_tool, at or path, got " + std::to_string(placements));
    }
    if (map.has("T_object_tool")) {
      Operation op;
      op.kind = tmpl.kind;
      op.label = tmpl.label;
      op.wrench_tool = tmpl.wrench_tool;
      op.tool_length_m = tmpl.tool_length_m;
      op.tool_radius_m = tmpl.tool_radius_m;
      op.T_object_tool = read_pose(r, map.get("T_object_tool"), map.child("T_object_tool"), true);
      task.operations.push_back(std::move(op));
    } else if (map.has("at")) {
      const Map at(r, map.get("at"), map.child("at"), {"face", "point_m", "angle_rad"});
      const BoxFace& face = read_face(r, object, at.get("face"), at.child("face"));
      const YAML::Node point_node = at.get("point_m");
      const Eigen::Vector2d uv = r.vector<2>(point_node, at.child("point_m"));
      require_on_face(r, face, uv, at.child("point_m"), point_node, "the point");
      const double angle =
          at.has("angle_rad") ? r.number(at.get("angle_rad"), at.child("angle_rad")) : 0.0;
      task.operations.push_back(operation_at_point(face, uv, tmpl, angle));
    } else {
      const Map path(r, map.get("path"), map.child("path"),
                     {"face", "count", "shape", "points_m", "closed", "centre_m", "size_m",
                      "angle_rad", "start_m", "end_m", "amplitude_m", "periods"});
      const BoxFace& face = read_face(r, object, path.get("face"), path.child("face"));
      const YAML::Node count_node = path.get("count");
      const long long count = r.integer(count_node, path.child("count"));
      if (count < 1 || count > 100000) {
        r.fail(path.child("count"), count_node, "must be between 1 and 100000, got " + describe(count_node));
      }
      const FacePath face_path = read_path_shape(r, path);
      for (const Eigen::Vector2d& uv : face_path.points_face_m) {
        require_on_face(r, face, uv, path.child("shape"), path.get("shape"), "a path point");
      }
      for (Operation& op : cuts_along_path(face, face_path, static_cast<int>(count), tmpl)) {
        task.operations.push_back(std::move(op));
      }
    }
  }
}

ArmJoints read_arm(const Reader& r, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar() && node.Scalar() == "neutral") return std::nullopt;
  if (!node.IsSequence()) {
    r.fail(key, node, "expected 'neutral' or a list of 7 joint values (rad), got " + describe(node));
  }
  const Eigen::Matrix<double, 7, 1> q = r.vector<7>(node, key);
  std::array<double, 7> joints{};
  for (int i = 0; i < 7; ++i) joints[static_cast<std::size_t>(i)] = q[i];
  return joints;
}

InitialConfiguration read_initial(const Reader& r, const YAML::Node& node) {
  const Map map(r, node, "initial", {"T_world_object", "arms", "gripper_opening_m"});
  InitialConfiguration initial;
  initial.T_world_object = read_pose(r, map.get("T_world_object"), map.child("T_world_object"), true);
  if (map.has("arms")) {
    const Map arms(r, map.get("arms"), map.child("arms"), {"left", "right"});
    if (arms.has("left")) initial.left_arm_rad = read_arm(r, arms.get("left"), arms.child("left"));
    if (arms.has("right")) {
      initial.right_arm_rad = read_arm(r, arms.get("right"), arms.child("right"));
    }
  }
  if (map.has("gripper_opening_m")) {
    const Map g(r, map.get("gripper_opening_m"), map.child("gripper_opening_m"), {"left", "right"});
    if (g.has("left")) initial.left_gripper_opening_m = r.non_negative(g.get("left"), g.child("left"));
    if (g.has("right")) {
      initial.right_gripper_opening_m = r.non_negative(g.get("right"), g.child("right"));
    }
  }
  return initial;
}

PlannerSettings read_settings(const Reader& r, const YAML::Node& node) {
  PlannerSettings settings;
  const Map map(r, node, "settings", {"stability", "sampler"});
  if (map.has("stability")) {
    const Map s(r, map.get("stability"), map.child("stability"),
                {"friction_edges", "friction_model", "required_margin", "carry_margin"});
    if (s.has("friction_edges")) {
      const YAML::Node edges_node = s.get("friction_edges");
      const long long edges = r.integer(edges_node, s.child("friction_edges"));
      if (edges < 3 || edges > 64) {
        r.fail(s.child("friction_edges"), edges_node,
               "must be an integer from 3 to 64, got " + describe(edges_node));
      }
      settings.stability.friction_edges = static_cast<int>(edges);
    }
    if (s.has("friction_model")) {  // issue 10: patch friction models (settings.hpp)
      const YAML::Node model_node = s.get("friction_model");
      const auto model = friction_model_from_string(r.string(model_node, s.child("friction_model")));
      if (!model) {
        r.fail(s.child("friction_model"), model_node,
               "expected corners, patch, twist or pressure, got " + describe(model_node));
      }
      settings.stability.friction_model = *model;
    }
    // Safety factors: below 1 a column (or a carry) would hold what cannot hold.
    const auto read_margin = [&](const char* key, double& value) {
      if (!s.has(key)) return;
      const YAML::Node margin_node = s.get(key);
      const double margin = r.number(margin_node, s.child(key));
      if (margin < 1.0) {
        r.fail(s.child(key), margin_node,
               "must be >= 1 (the margin at which Eq. 2 just holds), got " + describe(margin_node));
      }
      value = margin;
    };
    read_margin("required_margin", settings.stability.required_margin);
    read_margin("carry_margin", settings.stability.carry_margin);
  }
  if (map.has("sampler")) {
    const Map s(r, map.get("sampler"), map.child("sampler"), {"resolution", "seed"});
    if (s.has("resolution")) {
      const YAML::Node res_node = s.get("resolution");
      const auto resolution = sampler_resolution_from_string(r.string(res_node, s.child("resolution")));
      if (!resolution) {
        r.fail(s.child("resolution"), res_node,
               "expected coarse, medium or fine, got " + describe(res_node));
      }
      settings.sampler.resolution = *resolution;
    }
    if (s.has("seed")) {
      const YAML::Node seed_node = s.get("seed");
      const long long seed = r.integer(seed_node, s.child("seed"));
      if (seed < 0) r.fail(s.child("seed"), seed_node, "must be >= 0, got " + describe(seed_node));
      settings.sampler.seed = static_cast<std::uint64_t>(seed);
    }
  }
  return settings;
}

std::filesystem::path read_urdf(const Reader& r, const YAML::Node& node,
                                const std::filesystem::path& base_dir) {
  const Map map(r, node, "robot", {"urdf"});
  const YAML::Node urdf_node = map.get("urdf");
  const std::string text = r.string(urdf_node, map.child("urdf"));
  if (text.empty()) r.fail(map.child("urdf"), urdf_node, "expected a file path, got ''");
  std::filesystem::path path(text);
  if (path.is_relative() && !base_dir.empty()) path = base_dir / path;
  path = path.lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    r.fail(map.child("urdf"), urdf_node,
           "file '" + text + "' (resolved to '" + path.string() + "') does not exist or is not a file");
  }
  if (!std::ifstream(path).good()) {
    r.fail(map.child("urdf"), urdf_node, "file '" + path.string() + "' cannot be read");
  }
  return path;
}

Scene parse_document(const Reader& r, const YAML::Node& root, const std::filesystem::path& base_dir) {
  const Map top(r, root, "", {"robot", "object", "environment", "task", "initial", "settings"});
  std::filesystem::path urdf = read_urdf(r, top.get("robot"), base_dir);
  ObjectModel object = read_object(r, top.get("object"));
  EnvironmentModel environment = read_environment(r, top.get("environment"));
  TaskModel task;
  {
    const Map t(r, top.get("task"), "task", {"operations"});
    read_operations(r, object, t.get("operations"), t.child("operations"), task);
  }
  InitialConfiguration initial = read_initial(r, top.get("initial"));
  PlannerSettings settings = top.has("settings") ? read_settings(r, top.get("settings"))
                                                 : PlannerSettings{};
  return Scene{std::filesystem::path(r.file()), std::move(urdf), std::move(object),
               std::move(environment), std::move(task), initial, settings};
}

}  // namespace

Scene parse_scene(const std::string& yaml, const std::string& file_name_for_messages,
                  const std::filesystem::path& base_dir) {
  const Reader reader(file_name_for_messages);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name_for_messages, "", "not valid YAML: " + e.msg,
                     e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  try {
    return parse_document(reader, root, base_dir);
  } catch (const YAML::Exception& e) {  // should not happen: every access is checked first
    throw InputError(file_name_for_messages, "", "cannot read the YAML: " + e.msg,
                     e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
}

Scene load_scene(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string(), "", "is a folder, expected a scene file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the scene file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "cannot read the scene file");
  return parse_scene(text.str(), path.string(), path.parent_path());
}

}  // namespace holdfast
