#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>

#include "contourd/hmi/server.hpp"

namespace contourd::hmi {
namespace {

// The token is one line; anything longer than this is not a token file (and /dev/zero must not
// fill the memory).
constexpr std::size_t max_token_file_bytes = 4096;
// Short tokens are guessed; 16 characters is the least that is not (the action rate is limited
// too). Fewer than 8 different characters is a pattern, not a secret.
constexpr std::size_t min_token_chars = 16;
constexpr std::size_t min_distinct_chars = 8;

std::string octal_mode(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

}  // namespace

util::Result<std::string> read_token_file(const std::string& path) {
  const std::string where = "hmi.token_file " + path;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return util::fail(where + ": cannot read: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return util::fail(where +
                      ": not a regular file; allowed: a file holding the token (make one "
                      "with `contourd --make-token " +
                      path + "`)");
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    return util::fail(where + ": mode " + octal_mode(st.st_mode) +
                      " lets its group or others at the token; allowed: readable by its owner "
                      "only (run `chmod 600 " +
                      path + "`)");
  }
  std::array<char, max_token_file_bytes + 1> buffer{};
  std::size_t have = 0;
  while (have < buffer.size()) {
    const ssize_t n = ::read(fd, buffer.data() + have, buffer.size() - have);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    have += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (have > max_token_file_bytes) {
    return util::fail(where + ": more than " + std::to_string(max_token_file_bytes) +
                      " bytes; allowed: one line holding the token");
  }
  const std::string text(buffer.data(), have);
  const std::string line = text.substr(0, text.find('\n'));
  const std::size_t first = line.find_first_not_of(" \t\r");
  const std::size_t last = line.find_last_not_of(" \t\r");
  const std::string token =
      first == std::string::npos ? std::string() : line.substr(first, last - first + 1);
  const std::set<char> distinct(token.begin(), token.end());
  if (token.size() < min_token_chars || distinct.size() < min_distinct_chars) {
    return util::fail(where + ": the first line must hold the token, " +
                      std::to_string(min_token_chars) + " characters or more with at least " +
                      std::to_string(min_distinct_chars) +
                      " different ones (make one with `contourd --make-token FILE`)");
  }
  return token;
}

util::Result<std::string> make_token_file(const std::string& path) {
  const std::string where = "--make-token " + path;
  // 24 random bytes as 32 characters of base64url: 192 bits.
  std::array<unsigned char, 24> random{};
  std::size_t got = 0;
  while (got < random.size()) {
    const ssize_t n = ::getrandom(random.data() + got, random.size() - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return util::fail(where + ": no random bytes: " + std::strerror(errno));
    got += static_cast<std::size_t>(n);
  }
  static constexpr char alphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string token;
  for (std::size_t i = 0; i < random.size(); i += 3) {
    const unsigned v = (random[i] << 16) | (random[i + 1] << 8) | random[i + 2];
    for (int shift = 18; shift >= 0; shift -= 6) token += alphabet[(v >> shift) & 63];
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    return util::fail(
        where + ": cannot create: " + std::strerror(errno) +
        (errno == EEXIST ? " (a token is replaced by removing the old file first)" : ""));
  }
  const std::string line = token + "\n";
  const bool written = ::fchmod(fd, 0600) == 0 &&
                       ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const int e = errno;
  ::close(fd);
  if (!written) {
    ::unlink(path.c_str());
    return util::fail(where + ": cannot write: " + std::strerror(e));
  }
  return token;
}

}  // namespace contourd::hmi
