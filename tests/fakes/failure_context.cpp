#include "failure_context.hpp"

#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

namespace contourd::fakes {

std::string machine_load() {
  std::string one = "?", five = "?", fifteen = "?";
  std::ifstream("/proc/loadavg") >> one >> five >> fifteen;
  std::string text = "load average " + one + " / " + five + " / " + fifteen +
                     " (1 / 5 / 15 min) on " + std::to_string(std::thread::hardware_concurrency()) +
                     " CPUs";
  // The busiest processes as ps sees them: a look, not a measurement.
  if (FILE* ps = ::popen("ps -eo pcpu=,comm= --sort=-pcpu 2>/dev/null | head -n 6", "r")) {
    std::string busiest;
    char line[256];
    while (std::fgets(line, sizeof line, ps) != nullptr) {
      std::string l(line);
      while (!l.empty() && (l.back() == '\n' || l.back() == ' ')) l.pop_back();
      const std::size_t start = l.find_first_not_of(' ');
      const std::size_t gap = l.find(' ', start);
      if (start == std::string::npos || gap == std::string::npos) continue;
      busiest += (busiest.empty() ? "" : ", ") + l.substr(l.find_first_not_of(' ', gap)) + " " +
                 l.substr(start, gap - start) + " %";
    }
    ::pclose(ps);
    if (!busiest.empty()) text += "; busiest: " + busiest;
  }
  return text;
}

std::string tail(const std::string& text, int lines) {
  std::size_t at = text.size();
  if (at > 0 && text.back() == '\n') --at;
  for (int n = 0; n < lines && at > 0; ++n) {
    const std::size_t nl = text.rfind('\n', at - 1);
    if (nl == std::string::npos) return text;
    at = nl;
  }
  return at == 0 ? text : text.substr(at + 1);
}

}  // namespace contourd::fakes
