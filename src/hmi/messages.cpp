#include "messages.hpp"

#include <cmath>
#include <cstdio>

#include "contourd/control/control_law.hpp"

namespace contourd::hmi {
namespace {

/// Appends `"key":` to `out`, with a comma unless it opens the object.
void key(std::string& out, std::string_view name) {
  if (out.back() != '{') out += ',';
  out += '"';
  out += name;
  out += "\":";
}

void number(std::string& out, std::string_view name, double v, int decimals = 4) {
  key(out, name);
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  out += text;
}

void count(std::string& out, std::string_view name, unsigned long long v) {
  key(out, name);
  out += std::to_string(v);
}

void flag(std::string& out, std::string_view name, bool v) {
  key(out, name);
  out += v ? "true" : "false";
}

void text(std::string& out, std::string_view name, std::string_view v) {
  key(out, name);
  out += json_string(v);
}

void gains(std::string& out, std::string_view axis, const control::PidParams& p) {
  key(out, axis);
  out += '{';
  number(out, "kp", p.P, 6);
  number(out, "ki", p.I, 6);
  number(out, "kd", p.D, 6);
  number(out, "setpoint", p.setpoint, 4);
  out += '}';
}

}  // namespace

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(c));
          out += esc;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

std::string info_message(const ServerOptions& o) {
  std::string m = "{";
  text(m, "type", "info");
  text(m, "version", o.version);
  flag(m, "dry_run", o.dry_run);
  flag(m, "actions_enabled", !o.token.empty());
  number(m, "period_ms", o.period_ms, 3);
  m += '}';
  return m;
}

std::string sample_message(const Sample& s, double period_ms) {
  const runtime::TelemetryRecord& r = s.last;
  std::string m = "{";
  m.reserve(900);
  text(m, "type", "sample");
  number(m, "t_s", r.t_s, 3);
  count(m, "cycle", r.cycle);
  text(m, "state", runtime::to_string(r.state));
  text(m, "mode", control::to_string(r.mode));
  text(m, "authority", control::to_string(r.authority));
  text(m, "fault", runtime::to_string(r.fault));
  text(m, "fault_now", runtime::to_string(r.fault_now));
  if (s.fault_latched) {
    number(m, "fault_t_s", s.fault_t_s, 3);
    count(m, "fault_cycle", s.fault_cycle);
  } else {
    key(m, "fault_t_s");
    m += "null";
    key(m, "fault_cycle");
    m += "null";
  }
  flag(m, "link_connected", r.link_connected);
  count(m, "robot_seq", r.robot_seq);
  count(m, "behind", r.behind);
  number(m, "period_ms", period_ms, 3);
  number(m, "late_ms", static_cast<double>(r.late_us) * 1e-3, 3);
  number(m, "late_max_ms", s.late_max_ms, 3);
  count(m, "overruns", s.overruns);
  number(m, "dz_mm", r.dz_mm);
  number(m, "theta_x_deg", r.theta_x_deg);
  number(m, "theta_y_deg", r.theta_y_deg);
  number(m, "setpoint_dz_mm", r.setpoint_dz_mm);
  number(m, "setpoint_theta_x_deg", r.setpoint_theta_x_deg);
  number(m, "setpoint_theta_y_deg", r.setpoint_theta_y_deg);
  number(m, "s", r.s);
  number(m, "set_speed_mm_s", r.set_speed_mm_s, 2);
  number(m, "speed_mm_s", r.speed_mm_s, 2);
  flag(m, "motion", r.motion);
  flag(m, "neutral", r.neutral);
  m += '}';
  return m;
}

std::string settings_message(const SettingsView& v) {
  std::string m = "{";
  text(m, "type", "settings");
  key(m, "gains");
  m += '{';
  gains(m, "dz", v.gains.dz);
  gains(m, "theta_x", v.gains.theta_x);
  gains(m, "theta_y", v.gains.theta_y);
  m += '}';
  key(m, "reload");
  m += '{';
  text(m, "status", to_string(v.reload));
  text(m, "at", v.reload_at_utc);
  text(m, "message", v.reload_message);
  m += "}}";
  return m;
}

std::string state_message(const ServerOptions& o, const Sample& s, const SettingsView& v) {
  std::string m = "{";
  key(m, "info");
  m += info_message(o);
  key(m, "settings");
  m += settings_message(v);
  key(m, "sample");
  m += s.records > 0 ? sample_message(s, o.period_ms) : "null";
  m += '}';
  return m;
}

std::string action_reply(bool ok, std::string_view message) {
  std::string m = "{";
  flag(m, "ok", ok);
  text(m, "message", message);
  m += '}';
  return m;
}

}  // namespace contourd::hmi
