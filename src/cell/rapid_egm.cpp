// The RAPID program's Externally Guided Motion instructions (option 689-1, pose mode) on the
// cell's EgmController: EGMGetId, EGMReset, EGMGetState, EGMSetupUC, EGMActPose, EGMRunPose,
// EGMStop. EGMSetupUC's device must be a UdpUc device of the virtual I/O
// configuration (ControllerSetup::udpuc_devices); what the cell does not model (joint mode, path
// correction, frames other than the base frame, work objects other than wobj0, EGM_STOP_RAMP_DOWN,
// \Offset, a position correction gain other than 1) raises ERR_ARGVALERR naming it.
// Signatures: rapid_world_specs.cpp. The model: egm_controller.hpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rapid_routines.hpp"

namespace contourd::cell {
namespace {

// The predefined symbolic values (rapid/predefined.cpp numbers them from 1 in this order).
constexpr double egm_frame_base = 1;
constexpr double egm_stop_hold = 1;
constexpr std::array<const char*, egm_axes> axis_names{"X", "Y", "Z", "Rx", "Ry", "Rz"};

void check(const std::string& why, CallContext& ctx) {
  if (!why.empty()) ctx.raise(ErrorCode::ERR_ARGVALERR, why);
}

int& id_of(Arguments& args) { return args.ref("EGMid").as_handle().id; }

/// An optional num argument that must be finite and within [low, high].
std::optional<double> bounded(Arguments& args, const char* name, double low, double high,
                              const char* routine, CallContext& ctx) {
  if (!args.present(name)) return std::nullopt;
  const double v = number(args.get(name));
  if (!(v >= low && v <= high)) {
    ctx.raise(ErrorCode::ERR_ARGVALERR, std::string(routine) + " \\" + name + ": " +
                                            std::to_string(v) + " is outside " +
                                            std::to_string(low) + " to " + std::to_string(high));
  }
  return v;
}

void egm_setup_uc(RapidWorld& w, Arguments& args, CallContext& ctx) {
  if (args.present("Joint") || args.present("PathCorr") || !args.present("Pose")) {
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMSetupUC: the virtual cell models \\Pose mode only");
  }
  if (args.present("APTR"))
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMSetupUC \\APTR: not in the cell");
  const std::string& device = args.get("UCDevice").as_string();
  const auto known = std::find(w.udpuc_devices.begin(), w.udpuc_devices.end(), device);
  if (known == w.udpuc_devices.end()) {
    std::string allowed;
    for (const std::string& d : w.udpuc_devices) allowed += (allowed.empty() ? "" : ", ") + d;
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMSetupUC: no UdpUc device \"" + device +
                                            "\" in the I/O configuration (there is: " + allowed +
                                            ")");
  }
  // ABB's default \CommTimeout is 1 s.
  const double timeout = bounded(args, "CommTimeout", 0.004, 3600, "EGMSetupUC", ctx).value_or(1.0);
  check(w.egm.setup(id_of(args), timeout), ctx);
}

void egm_act_pose(RapidWorld& w, Arguments& args, CallContext& ctx) {
  require_wobj0(args, ctx);
  for (const char* frame : {"CorrFrame", "SensorFrame"}) {
    if (!is_identity(pose_of(args.get(frame)))) {
      ctx.raise(ErrorCode::ERR_ARGVALERR,
                std::string("EGMActPose ") + frame + ": the virtual cell models the base frame");
    }
  }
  for (const char* type : {"CorrFrType", "SensorFrType"}) {
    if (number(args.get(type)) != egm_frame_base) {
      ctx.raise(ErrorCode::ERR_ARGVALERR,
                std::string("EGMActPose ") + type + ": the virtual cell models EGM_FRAME_BASE");
    }
  }
  EgmActivation a;
  a.tcp_z_mm = args.present("Tool") ? tcp_z_of(args.get("Tool"), ctx) : 0.0;
  for (std::size_t i = 0; i < egm_axes; ++i) {
    if (!args.present(axis_names[i])) continue;
    const Value& m = args.get(axis_names[i]);
    const EgmLimit l{number(*m.field("min")), number(*m.field("max"))};
    if (!(l.min <= l.max)) {
      ctx.raise(ErrorCode::ERR_ARGVALERR,
                std::string("EGMActPose \\") + axis_names[i] + ": egm_minmax.min is above max");
    }
    a.limits[i] = l;
  }
  a.lp_filter_hz = bounded(args, "LpFilter", 0, 1000, "EGMActPose", ctx).value_or(0.0);
  // \SampleRate in ms: a multiple of the controller's 4 ms (ABB's default is 4).
  const double rate_ms = bounded(args, "SampleRate", 4, 1000, "EGMActPose", ctx).value_or(4.0);
  if (std::fmod(rate_ms, 4.0) != 0.0) {
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMActPose \\SampleRate: a multiple of 4 ms");
  }
  a.sample_rate_s = rate_ms / 1000.0;
  // Joint-space limits: checked, not modelled (the cell has no joints).
  bounded(args, "MaxPosDeviation", 0, 1e6, "EGMActPose", ctx);
  bounded(args, "MaxSpeedDeviation", 0, 1e6, "EGMActPose", ctx);
  a.stream_start = args.present("StreamStart");
  check(w.egm.activate(id_of(args), a, ctx.host().now_s()), ctx);
}

void egm_run_pose(RapidWorld& w, Arguments& args, CallContext& ctx) {
  if (number(args.get("Mode")) != egm_stop_hold) {
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMRunPose: the virtual cell models EGM_STOP_HOLD");
  }
  if (args.present("Offset"))
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMRunPose \\Offset: not in the cell");
  if (args.present("PosCorrGain") && number(args.get("PosCorrGain")) != 1.0) {
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMRunPose \\PosCorrGain: the cell models 1 only");
  }
  EgmRunOptions o;
  for (std::size_t i = 0; i < egm_axes; ++i) o.axes[i] = args.present(axis_names[i]);
  // ABB's defaults: \CondTime 1 s, \RampInTime 1 s.
  o.cond_time_s = bounded(args, "CondTime", 0, 1e9, "EGMRunPose", ctx).value_or(1.0);
  o.ramp_in_s = bounded(args, "RampInTime", 0, 1e6, "EGMRunPose", ctx).value_or(1.0);
  bounded(args, "RampOutTime", 0, 1e6, "EGMRunPose", ctx);
  check(w.egm.run(id_of(args), o, ctx.host().now_s()), ctx);
  if (args.present("NoWaitCond")) return;
  const auto over = [&w] { return !w.egm.running(); };
  ctx.wait(over, std::numeric_limits<double>::infinity());
  if (w.egm.last_end() == EgmRunEnd::comm_timeout) {
    ctx.raise(ErrorCode::ERR_UDPUC_COMM,
              "EGMRunPose: no message from the sensor within \\CommTimeout");
  }
}

void egm_stop(RapidWorld& w, Arguments& args, CallContext& ctx) {
  if (number(args.get("Mode")) != egm_stop_hold) {
    ctx.raise(ErrorCode::ERR_ARGVALERR, "EGMStop: the virtual cell models EGM_STOP_HOLD");
  }
  check(w.egm.stop(id_of(args)), ctx);
}

}  // namespace

void add_egm_routines(rapid::Engine& engine, RapidWorld& w) {
  engine.add_instruction(world_spec("EGMGetId"),
                         [&w](Arguments& a, CallContext& c) { check(w.egm.get_id(id_of(a)), c); });
  engine.add_instruction(world_spec("EGMReset"),
                         [&w](Arguments& a, CallContext&) { w.egm.reset(id_of(a)); });
  engine.add_function(world_spec("EGMGetState"), [&w](Arguments& a, CallContext&) {
    return Value("egmstate", static_cast<float>(static_cast<int>(w.egm.state(id_of(a)))));
  });
  add_world_instructions(engine, w,
                         {{"EGMSetupUC", egm_setup_uc},
                          {"EGMActPose", egm_act_pose},
                          {"EGMRunPose", egm_run_pose},
                          {"EGMStop", egm_stop}});
}

}  // namespace contourd::cell
