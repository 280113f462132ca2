#pragma once
// Ground truth, one CSV row per robot cycle (per status frame), taken when the daemon reads the
// sensors: what the sensors cannot tell (contact, the angle to the surface normal, the speed along
// the surface) next to the commanded and executed poses, and the counts and extremes of every
// physics step since the previous row (step_truth.hpp), so nothing between two samples is
// unseen. Fixed formatting, so two lockstep runs with one seed give byte-identical files.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "contourd/cell/geometry/pose.hpp"
#include "contourd/cell/sim/adc.hpp"
#include "contourd/cell/sim/step_truth.hpp"
#include "contourd/util/result.hpp"

namespace contourd::cell {

struct TruthRow {
  double t_s = 0.0;
  std::uint32_t seq = 0;           ///< the status frame's seq
  std::uint32_t status_flags = 0;  ///< its flags
  bool contact = false;            ///< plate touched (normal force above 0.1 N) within 10 ms
  double contact_force_N = 0.0;    ///< normal force now
  bool in_range = false;           ///< every joint more than 0.5 mm / 0.5 deg inside its range
  double extension_mm = 0.0;       ///< true joint positions
  double theta_x_deg = 0.0;
  double theta_y_deg = 0.0;
  double tool_normal_angle_deg = 0.0;   ///< tool axis to the surface normal at the contact
  double plate_normal_angle_deg = 0.0;  ///< plate face to the surface under it
  double tcp_speed_mm_s = 0.0;          ///< pivot speed along the surface over the last cycle
  double flange_speed_mm_s = 0.0;       ///< robot flange speed over the last cycle
  Vec3 tcp_mm = Vec3::Zero();           ///< plate pivot (the physical TCP), base frame
  double surface_z_mm = 0.0;            ///< surface height under the pivot
  Pose commanded_tcp;                   ///< the last commanded target (as in the status frame)
  Pose executed_tcp;                    ///< executed flange through the current tool data
  AdcCounts adc;                        ///< the counts the daemon reads this cycle
  TruthSpan span;  ///< the physics steps since the previous row (none: the extremes are this row's)
};

class TruthLog {
 public:
  static util::Result<std::unique_ptr<TruthLog>> create(const std::string& path);
  ~TruthLog();
  TruthLog(const TruthLog&) = delete;
  TruthLog& operator=(const TruthLog&) = delete;

  void write(const TruthRow& row);
  /// Flushes; false when any write failed.
  bool close();
  std::uint64_t rows() const { return rows_; }

  static const char* header();

 private:
  explicit TruthLog(std::FILE* f) : file_(f) {}
  std::FILE* file_;
  std::uint64_t rows_ = 0;
  bool failed_ = false;
};

}  // namespace contourd::cell
