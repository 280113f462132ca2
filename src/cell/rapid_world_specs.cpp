#include "rapid_world_specs.hpp"

#include <stdexcept>
#include <string>

namespace contourd::cell {
namespace {

using rapid::ParamSpec;
using rapid::RoutineSpec;
using Mode = ParamSpec::Mode;

ParamSpec required(std::string name, std::string type, Mode mode = Mode::in) {
  return ParamSpec{std::move(name), std::move(type), mode, false, false, 0};
}
ParamSpec optional(std::string name, std::string type, Mode mode = Mode::in, int group = 0) {
  return ParamSpec{std::move(name), std::move(type), mode, true, false, group};
}
ParamSpec flag(std::string name, int group = 0) {
  return ParamSpec{std::move(name), "switch", Mode::in, true, true, group};
}

std::vector<RoutineSpec> make_specs() {
  return {
      // Socket messaging (option 616-1 PC Interface).
      {"SocketCreate", {required("Socket", "socketdev", Mode::var), flag("UDP")}, std::nullopt},
      {"SocketBind",
       {required("Socket", "socketdev", Mode::var), required("LocalAddress", "string"),
        required("LocalPort", "num")},
       std::nullopt},
      {"SocketListen", {required("Socket", "socketdev", Mode::var)}, std::nullopt},
      {"SocketAccept",
       {required("Socket", "socketdev", Mode::var),
        required("ClientSocket", "socketdev", Mode::var),
        optional("ClientAddress", "string", Mode::var), optional("Time", "num")},
       std::nullopt},
      {"SocketReceive",
       {required("Socket", "socketdev", Mode::var), optional("Str", "string", Mode::var, 1),
        optional("RawData", "rawbytes", Mode::var, 1), optional("Data", "byte{*}", Mode::var, 1),
        optional("ReadNoOfBytes", "num"), optional("NoRecBytes", "num", Mode::var),
        optional("Time", "num")},
       std::nullopt},
      {"SocketSend",
       {required("Socket", "socketdev", Mode::var), optional("Str", "string", Mode::in, 1),
        optional("RawData", "rawbytes", Mode::var, 1), optional("Data", "byte{*}", Mode::in, 1),
        optional("NoOfBytes", "num")},
       std::nullopt},
      {"SocketClose", {required("Socket", "socketdev", Mode::var)}, std::nullopt},
      // Motion.
      {"MoveL",
       {flag("Conc"), required("ToPoint", "robtarget"), required("Speed", "speeddata"),
        optional("V", "num", Mode::in, 1), optional("T", "num", Mode::in, 1),
        required("Zone", "zonedata"), optional("Z", "num"),
        required("Tool", "tooldata", Mode::pers), optional("WObj", "wobjdata", Mode::pers),
        flag("Corr")},
       std::nullopt},
      {"StopMove", {flag("Quick"), flag("AllMotionTasks")}, std::nullopt},
      {"StartMove", {flag("AllMotionTasks")}, std::nullopt},
      {"ClearPath", {}, std::nullopt},
      {"WaitRob", {flag("InPos", 1), flag("ZeroSpeed", 1)}, std::nullopt},
      {"CRobT",
       {optional("TaskName", "string"), optional("Tool", "tooldata", Mode::pers),
        optional("WObj", "wobjdata", Mode::pers)},
       "robtarget"},
      {"IsStopMoveAct", {flag("FromMoveTask", 1), flag("FromNonMoveTask", 1)}, "bool"},
      {"ConfL", {flag("On", 1), flag("Off", 1)}, std::nullopt},
      // Externally Guided Motion (option 689-1), pose mode.
      {"EGMGetId", {required("EGMid", "egmident", Mode::var)}, std::nullopt},
      {"EGMReset", {required("EGMid", "egmident", Mode::var)}, std::nullopt},
      {"EGMGetState", {required("EGMid", "egmident", Mode::var)}, "egmstate"},
      {"EGMSetupUC",
       {required("MecUnit", "mecunit"), required("EGMid", "egmident", Mode::var),
        required("ConfName", "string"), required("UCDevice", "string"), flag("Pose", 1),
        flag("Joint", 1), flag("PathCorr", 1), flag("APTR"), optional("CommTimeout", "num")},
       std::nullopt},
      {"EGMActPose",
       {required("EGMid", "egmident", Mode::var), flag("StreamStart"),
        optional("Tool", "tooldata", Mode::pers), optional("WObj", "wobjdata", Mode::pers),
        required("CorrFrame", "pose"), required("CorrFrType", "egmframetype"),
        required("SensorFrame", "pose"), required("SensorFrType", "egmframetype"),
        optional("X", "egm_minmax"), optional("Y", "egm_minmax"), optional("Z", "egm_minmax"),
        optional("Rx", "egm_minmax"), optional("Ry", "egm_minmax"), optional("Rz", "egm_minmax"),
        optional("LpFilter", "num"), optional("SampleRate", "num"),
        optional("MaxPosDeviation", "num"), optional("MaxSpeedDeviation", "num")},
       std::nullopt},
      {"EGMRunPose",
       {required("EGMid", "egmident", Mode::var), required("Mode", "egmstopmode"),
        flag("NoWaitCond"), flag("X"), flag("Y"), flag("Z"), flag("Rx"), flag("Ry"), flag("Rz"),
        optional("CondTime", "num"), optional("RampInTime", "num"), optional("RampOutTime", "num"),
        optional("Offset", "pose"), optional("PosCorrGain", "num")},
       std::nullopt},
      {"EGMStop",
       {required("EGMid", "egmident", Mode::var), required("Mode", "egmstopmode"),
        optional("RampOutTime", "num")},
       std::nullopt},
      // Digital outputs.
      {"AliasIO",
       {required("FromSignal", "anytype"), required("ToSignal", "anytype", Mode::var)},
       std::nullopt},
      {"SetDO",
       {optional("SDelay", "num", Mode::in, 1), flag("Sync", 1), required("Signal", "signaldo"),
        required("Value", "dionum")},
       std::nullopt},
      {"PulseDO",
       {flag("High"), optional("PLength", "num"), required("Signal", "signaldo")},
       std::nullopt},
  };
}

}  // namespace

const std::vector<RoutineSpec>& world_routine_specs() {
  static const std::vector<RoutineSpec> specs = make_specs();
  return specs;
}

const RoutineSpec& world_spec(std::string_view name) {
  for (const RoutineSpec& s : world_routine_specs()) {
    if (s.name == name) return s;
  }
  throw std::logic_error("no world routine " + std::string(name));
}

}  // namespace contourd::cell
