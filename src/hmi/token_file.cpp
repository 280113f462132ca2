#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "contourd/hmi/server.hpp"

namespace contourd::hmi {

util::Result<std::string> read_token_file(const std::string& path) {
  const std::string where = "hmi.token_file " + path;
  std::ifstream in(path);
  if (!in) return util::fail(where + ": cannot read: " + std::strerror(errno));
  std::string line;
  std::getline(in, line);
  const std::size_t first = line.find_first_not_of(" \t\r");
  const std::size_t last = line.find_last_not_of(" \t\r");
  std::string token =
      first == std::string::npos ? std::string() : line.substr(first, last - first + 1);
  // Short tokens are guessed; 16 characters is the least that is not (the action rate is
  // limited too, but only across the whole server).
  if (token.size() < 16) {
    return util::fail(where +
                      ": the first line must hold the token, 16 characters or more (e.g. `head -c "
                      "24 /dev/urandom | base64`)");
  }
  return token;
}

}  // namespace contourd::hmi
