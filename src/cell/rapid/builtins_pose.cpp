// Pose math on the cell's own poses (include/contourd/cell/geometry/pose.hpp): RelTool, Offs,
// OrientZYX, EulerZYX, NOrient, PoseMult, PoseInv, PoseVect. Computed in binary64 from the num
// components, each result component rounded once to num.
#include <cmath>
#include <string>

#include "builtins.hpp"
#include "contourd/cell/geometry/pose.hpp"
#include "errors.hpp"

namespace contourd::cell::rapid {
namespace {

using cell::Orient;
using cell::Pose;
using cell::Vec3;

double c(const Value& record, std::size_t i) {
  return std::get<Record>(record.storage()).fields[i].second.as_num();
}

Vec3 to_vec(const Value& pos) { return Vec3(c(pos, 0), c(pos, 1), c(pos, 2)); }
Orient to_orient(const Value& o) { return Orient{c(o, 0), c(o, 1), c(o, 2), c(o, 3)}; }
Pose to_pose(const Value& p) {  // a pose or a robtarget: trans and rot first
  const Record& r = std::get<Record>(p.storage());
  return Pose{to_vec(r.fields[0].second), to_orient(r.fields[1].second)};
}

float checked(double v, std::string_view what) {
  const float f = static_cast<float>(v);
  if (!std::isfinite(f)) {
    throw RapidError(ErrorCode::ERR_NUMOVERFLOW, std::string(what) + ": numeric overflow");
  }
  return f;
}

void set(Value& record, std::size_t i, double v, std::string_view what) {
  std::get<Record>(record.storage()).fields[i].second.storage() = checked(v, what);
}

void put_vec(Value& pos, const Vec3& v, std::string_view what) {
  for (std::size_t i = 0; i < 3; ++i) set(pos, i, v[static_cast<Eigen::Index>(i)], what);
}
void put_orient(Value& o, const Orient& q, std::string_view what) {
  set(o, 0, q.q1, what);
  set(o, 1, q.q2, what);
  set(o, 2, q.q3, what);
  set(o, 3, q.q4, what);
}
/// `target` (a pose or a robtarget) with trans and rot replaced.
void put_pose(Value& target, const Pose& p, std::string_view what) {
  Record& r = std::get<Record>(target.storage());
  put_vec(r.fields[0].second, p.trans, what);
  put_orient(r.fields[1].second, p.rot, what);
}

double arg(Arguments& a, std::string_view name) {
  return a.present(name) ? static_cast<double>(a.get(name).as_num()) : 0.0;
}

}  // namespace

void add_pose_builtins(RoutineTable& t, BuiltinEnv env) {
  const TypeTable& ty = env.types;
  const TypeTable* types = &env.types;
  add_builtin(t, ty,
              "FUNC robtarget RelTool(robtarget Point, num Dx, num Dy, num Dz, \\num Rx, "
              "\\num Ry, \\num Rz)",
              [](Arguments& a, CallContext&) {
                Value out = a.get("Point");
                const Pose p =
                    cell::rel_tool(to_pose(out), arg(a, "Dx"), arg(a, "Dy"), arg(a, "Dz"),
                                   {arg(a, "Rx"), arg(a, "Ry"), arg(a, "Rz")});
                put_pose(out, p, "RelTool");
                return out;
              });
  add_builtin(t, ty, "FUNC robtarget Offs(robtarget Point, num XOffset, num YOffset, num ZOffset)",
              [](Arguments& a, CallContext&) {
                Value out = a.get("Point");
                Pose p = to_pose(out);
                p.trans += Vec3(arg(a, "XOffset"), arg(a, "YOffset"), arg(a, "ZOffset"));
                put_pose(out, p, "Offs");
                return out;
              });
  add_builtin(t, ty, "FUNC orient OrientZYX(num ZAngle, num YAngle, num XAngle)",
              [types](Arguments& a, CallContext&) {
                Value out = types->default_value(types->orient());
                put_orient(out,
                           cell::orient_zyx(arg(a, "ZAngle"), arg(a, "YAngle"), arg(a, "XAngle")),
                           "OrientZYX");
                return out;
              });
  add_builtin(
      t, ty, "FUNC num EulerZYX(\\switch X | switch Y | switch Z, orient Rotation)",
      [](Arguments& a, CallContext&) {
        const cell::Axis axis = a.present("X")   ? cell::Axis::x
                                : a.present("Y") ? cell::Axis::y
                                                 : cell::Axis::z;
        return Value::num(checked(cell::euler_zyx(axis, to_orient(a.get("Rotation"))), "EulerZYX"));
      },
      {"X"});
  add_builtin(t, ty, "FUNC orient NOrient(orient Rotation)", [](Arguments& a, CallContext&) {
    Value out = a.get("Rotation");
    const Orient q = to_orient(out);
    const double n = std::sqrt(q.q1 * q.q1 + q.q2 * q.q2 + q.q3 * q.q3 + q.q4 * q.q4);
    if (n == 0.0) throw RapidError(ErrorCode::ERR_ARGVALERR, "NOrient of [0,0,0,0]");
    put_orient(out, cell::n_orient(q), "NOrient");
    return out;
  });
  add_builtin(t, ty, "FUNC pose PoseMult(pose Pose1, pose Pose2)", [](Arguments& a, CallContext&) {
    Value out = a.get("Pose1");
    put_pose(out, cell::pose_mult(to_pose(a.get("Pose1")), to_pose(a.get("Pose2"))), "PoseMult");
    return out;
  });
  add_builtin(t, ty, "FUNC pose PoseInv(pose Pose)", [](Arguments& a, CallContext&) {
    Value out = a.get("Pose");
    put_pose(out, cell::pose_inv(to_pose(out)), "PoseInv");
    return out;
  });
  add_builtin(t, ty, "FUNC num DotProd(pos Vector1, pos Vector2)", [](Arguments& a, CallContext&) {
    return Value::num(static_cast<float>(to_vec(a.get("Vector1")).dot(to_vec(a.get("Vector2")))));
  });
  add_builtin(t, ty, "FUNC pos PoseVect(pose Pose, pos Pos)", [](Arguments& a, CallContext&) {
    Value out = a.get("Pos");
    put_vec(out, cell::pose_vect(to_pose(a.get("Pose")), to_vec(out)), "PoseVect");
    return out;
  });
}

}  // namespace contourd::cell::rapid
