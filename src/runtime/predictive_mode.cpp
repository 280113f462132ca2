#include "contourd/runtime/predictive_mode.hpp"

#include "model_prediction.hpp"

namespace contourd::runtime {
namespace {

/// The predictive mode off (the paper's law): nothing to follow, nothing predicted.
class NoPrediction final : public PredictiveMode {
 public:
  void restart() override {}
  void observe_status(const io::RobotLink&, util::Nanos, util::Nanos) override {}
  void observe_reading(const io::SensorRead&, util::Nanos) override {}
  prediction::ToolPrediction predict() const override { return {}; }  // status off
  void control_computed(const control::ControlOutput&) override {}
  void command_sent(const protocol::CommandFrame&, std::uint32_t, util::Nanos) override {}
  double lag_ms() const override { return -1.0; }
};

}  // namespace

std::unique_ptr<PredictiveMode> make_predictive_mode(const config::Config& cfg) {
  if (cfg.prediction.enabled) return std::make_unique<ModelPrediction>(cfg);
  return std::make_unique<NoPrediction>();
}

}  // namespace contourd::runtime
