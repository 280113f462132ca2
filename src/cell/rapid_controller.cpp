#include "rapid_controller.hpp"

#include <fstream>
#include <sstream>

namespace contourd::cell {
namespace {

/// A program that never waits (a loop without a waiting instruction) would hold the simulation
/// at one instant: after this many runs in one step the cell stops it.
constexpr int max_runs_per_step = 100000;

}  // namespace

std::optional<std::string> read_module(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

RapidController::RapidController(const ControllerSetup& setup, MotionModel& motion,
                                 ProgramOutput& output, std::function<double()> now_s)
    : setup_(setup),
      engine_(std::make_unique<rapid::Engine>()),
      world_(motion, output, std::move(now_s), setup.dt_s) {
  world_.engine = engine_.get();
  world_.lookahead_moves = setup.lookahead_moves;
  world_.pc_address = setup.pc_address;
  world_.digital_outputs = setup.digital_outputs;
  world_.udpuc_devices = setup.udpuc_devices;
}

RapidController::~RapidController() { engine_->stop(); }

util::Result<std::unique_ptr<RapidController>> RapidController::load(
    const ControllerSetup& setup, MotionModel& motion, ProgramOutput& output,
    std::function<double()> now_s) {
  const std::optional<std::string> source = read_module(setup.module_path);
  if (!source) return util::fail(setup.module_path + ": cannot read the RAPID module");
  std::unique_ptr<RapidController> c(new RapidController(setup, motion, output, std::move(now_s)));
  add_socket_routines(*c->engine_, c->world_);
  add_motion_routines(*c->engine_, c->world_);
  add_io_routines(*c->engine_, c->world_);
  add_egm_routines(*c->engine_, c->world_);
  const std::vector<rapid::Diagnostic> problems = c->engine_->load(*source, setup.module_path);
  if (!problems.empty()) {
    std::string text;
    for (const rapid::Diagnostic& d : problems) text += (text.empty() ? "" : "\n") + d.str();
    return util::fail(std::move(text));
  }
  return c;
}

void RapidController::start() { engine_->start(*this); }

void RapidController::step() {
  world_.end_pulses(now_s());
  for (int runs = 0; engine_->step(); ++runs) {
    if (runs == max_runs_per_step) {
      log("the program ran " + std::to_string(max_runs_per_step) +
          " times at one instant without waiting; the cell stops it");
      engine_->stop();
      return;
    }
  }
}

bool RapidController::stopped() const { return engine_->phase() == rapid::Phase::stopped; }

const std::string& RapidController::stop_message() const { return engine_->stop_message(); }

void RapidController::log(std::string_view line) {
  event_log_.emplace_back(line);
  if (setup_.log != nullptr) {
    std::fprintf(setup_.log, "contour-cell: t=%.3f s: RAPID: %.*s\n", now_s(),
                 static_cast<int>(line.size()), line.data());
  }
}

}  // namespace contourd::cell
