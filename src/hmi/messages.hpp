#pragma once
// The page's JSON: what the WebSocket streams and /api/state answers (src/hmi/README.md,
// "Messages"). Built on the HMI thread; the page ignores what it does not know.
#include <string>
#include <string_view>

#include "contourd/hmi/feed.hpp"
#include "contourd/hmi/server.hpp"
#include "contourd/hmi/settings_board.hpp"

namespace contourd::hmi {

/// `text` as a JSON string literal, quotes included.
std::string json_string(std::string_view text);

std::string info_message(const ServerOptions& options);
/// Requires sample.records > 0.
std::string sample_message(const Sample& sample, double period_ms);
std::string settings_message(const SettingsView& settings);
/// {"info":..., "settings":..., "sample":...|null}
std::string state_message(const ServerOptions& options, const Sample& sample,
                          const SettingsView& settings);
/// {"ok":true|false,"message":"..."}
std::string action_reply(bool ok, std::string_view message);

}  // namespace contourd::hmi
