#include "contourd/cell/sim/truth_log.hpp"

#include <cerrno>
#include <cstring>

namespace contourd::cell {

const char* TruthLog::header() {
  return "t_s,seq,status_flags,contact,contact_force_N,in_range,extension_mm,theta_x_deg,"
         "theta_y_deg,tool_normal_angle_deg,plate_normal_angle_deg,tcp_speed_mm_s,"
         "flange_speed_mm_s,tcp_x_mm,tcp_y_mm,tcp_z_mm,surface_z_mm,cmd_x_mm,cmd_y_mm,cmd_z_mm,"
         "cmd_ez_deg,cmd_ey_deg,cmd_ex_deg,exec_x_mm,exec_y_mm,exec_z_mm,exec_ez_deg,exec_ey_deg,"
         "exec_ex_deg,adc_dz,adc_theta_x,adc_theta_y,steps,contact_steps,in_range_steps,flat_steps,"
         "extension_min_mm,extension_max_mm,theta_x_min_deg,theta_x_max_deg,theta_y_min_deg,"
         "theta_y_max_deg,plate_angle_max_deg,tool_angle_max_deg\n";
}

util::Result<std::unique_ptr<TruthLog>> TruthLog::create(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    return util::fail("cannot open the truth file " + path + ": " + std::strerror(errno));
  }
  std::unique_ptr<TruthLog> log(new TruthLog(f));
  std::setvbuf(f, nullptr, _IOFBF, 1 << 16);
  log->failed_ = std::fputs(header(), f) < 0;
  return log;
}

TruthLog::~TruthLog() { close(); }

void TruthLog::write(const TruthRow& r) {
  const EulerZyxDeg c = euler_zyx(r.commanded_tcp.rot);
  const EulerZyxDeg e = euler_zyx(r.executed_tcp.rot);
  // A row without steps of its own (two samples in one step) reports its own values as extremes.
  TruthSpan span = r.span;
  if (span.steps == 0) {
    span.add(StepTruth{r.contact, r.in_range, r.extension_mm, r.theta_x_deg, r.theta_y_deg,
                       r.plate_normal_angle_deg, r.tool_normal_angle_deg});
    span.steps = span.contact_steps = span.in_range_steps = span.flat_steps = 0;
  }
  const int n = std::fprintf(
      file_,
      "%.3f,%u,%u,%d,%.3f,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
      "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%llu,%llu,%llu,%llu,%.4f,%.4f,"
      "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
      r.t_s, r.seq, r.status_flags, r.contact ? 1 : 0, r.contact_force_N, r.in_range ? 1 : 0,
      r.extension_mm, r.theta_x_deg, r.theta_y_deg, r.tool_normal_angle_deg,
      r.plate_normal_angle_deg, r.tcp_speed_mm_s, r.flange_speed_mm_s, r.tcp_mm.x(), r.tcp_mm.y(),
      r.tcp_mm.z(), r.surface_z_mm, r.commanded_tcp.trans.x(), r.commanded_tcp.trans.y(),
      r.commanded_tcp.trans.z(), c.ez, c.ey, c.ex, r.executed_tcp.trans.x(),
      r.executed_tcp.trans.y(), r.executed_tcp.trans.z(), e.ez, e.ey, e.ex, r.adc.raw[0],
      r.adc.raw[1], r.adc.raw[2], static_cast<unsigned long long>(span.steps),
      static_cast<unsigned long long>(span.contact_steps),
      static_cast<unsigned long long>(span.in_range_steps),
      static_cast<unsigned long long>(span.flat_steps), span.extension_min_mm,
      span.extension_max_mm, span.theta_x_min_deg, span.theta_x_max_deg, span.theta_y_min_deg,
      span.theta_y_max_deg, span.plate_angle_max_deg, span.tool_angle_max_deg);
  failed_ = failed_ || n < 0;
  ++rows_;
}

bool TruthLog::close() {
  if (file_ == nullptr) return !failed_;
  failed_ = std::fclose(file_) != 0 || failed_;
  file_ = nullptr;
  return !failed_;
}

}  // namespace contourd::cell
