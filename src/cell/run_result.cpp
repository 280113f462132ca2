#include "run_result.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace contourd::cell {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::isfinite(v) ? v : 0.0);
  return buf;
}

double rms(double sum_sq, std::uint64_t n) {
  return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
}

/// The larger magnitude of a span's extremes (0 for a span without steps).
double max_abs(double lo, double hi) {
  return std::isfinite(lo) && std::isfinite(hi) ? std::max(std::abs(lo), std::abs(hi)) : 0.0;
}

}  // namespace

std::string to_json(const RunResult& r) {
  const TruthSpan& t = r.truth;
  const auto count = [](std::uint64_t n) { return std::to_string(n); };
  return std::string("{\n  \"end\": \"") + to_code(r.end) + "\",\n  \"end_text\": \"" +
         to_string(r.end) + "\",\n  \"planned_end\": \"" + to_string(r.planned_end) +
         "\",\n  \"far_edge\": \"" + to_string(r.far_edge) +
         "\",\n  \"completed\": " + (completes(r.planned_end, r.end) ? "true" : "false") +
         ",\n  \"t_s\": " + number(r.t_s) + ",\n  \"physics_steps\": " + count(t.steps) +
         ",\n  \"contact_steps\": " + count(t.contact_steps) +
         ",\n  \"in_range_steps\": " + count(t.in_range_steps) +
         ",\n  \"flat_steps\": " + count(t.flat_steps) +
         ",\n  \"flat_limit_deg\": " + number(flat_limit_deg) +
         ",\n  \"rms_dz_mm\": " + number(rms(t.sum_sq_extension, t.steps)) +
         ",\n  \"max_abs_dz_mm\": " + number(max_abs(t.extension_min_mm, t.extension_max_mm)) +
         ",\n  \"rms_theta_x_deg\": " + number(rms(t.sum_sq_theta_x, t.steps)) +
         ",\n  \"max_abs_theta_x_deg\": " + number(max_abs(t.theta_x_min_deg, t.theta_x_max_deg)) +
         ",\n  \"rms_theta_y_deg\": " + number(rms(t.sum_sq_theta_y, t.steps)) +
         ",\n  \"max_abs_theta_y_deg\": " + number(max_abs(t.theta_y_min_deg, t.theta_y_max_deg)) +
         ",\n  \"rms_plate_angle_deg\": " + number(rms(t.sum_sq_plate_angle, t.steps)) +
         ",\n  \"max_plate_angle_deg\": " + number(t.plate_angle_max_deg) +
         ",\n  \"rms_tool_angle_deg\": " + number(rms(t.sum_sq_tool_angle, t.steps)) +
         ",\n  \"max_tool_angle_deg\": " + number(t.tool_angle_max_deg) + "\n}\n";
}

util::Status write_run_result(const std::string& path, const RunResult& r) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    return util::fail("cannot open the result file " + path + ": " + std::strerror(errno));
  }
  const std::string text = to_json(r);
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) return util::fail("writing the result file " + path + " failed");
  return {};
}

}  // namespace contourd::cell
