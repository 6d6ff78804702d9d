// A minimal blocking HTTP / WebSocket client over loopback TCP for tests and benchmarks
// (RFC 6455 framing: client frames masked, no extensions).
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace corniche::http::testing {

/// Opens a TCP connection to 127.0.0.1:port; -1 on failure.
inline int connect_loopback(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

inline bool send_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

/// Status code and body of one HTTP/1.0 GET of a raw (unencoded) request target.
struct HttpResponse {
  int status = 0;
  std::string headers, body;
};

inline HttpResponse http_request(int port, const std::string& method, const std::string& target) {
  HttpResponse r;
  const int fd = connect_loopback(port);
  if (fd < 0) return r;
  const std::string req = method + " " + target + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
  send_all(fd, req.data(), req.size());
  std::string all;
  char buf[4096];
  for (ssize_t k; (k = ::recv(fd, buf, sizeof buf, 0)) > 0;) all.append(buf, k);
  ::close(fd);
  const auto sp = all.find(' ');
  if (sp != std::string::npos) r.status = std::atoi(all.c_str() + sp + 1);
  const auto end = all.find("\r\n\r\n");
  if (end != std::string::npos) {
    r.headers = all.substr(0, end);
    r.body = all.substr(end + 4);
  }
  return r;
}

/// One received WebSocket message.
struct WsMessage {
  int opcode = 0;  // 1 text, 2 binary, 8 close
  std::string data;
};

/// A WebSocket client connection.
class WsClient {
 public:
  /// Connects and performs the handshake on /ws; check ok().
  explicit WsClient(int port, const std::string& path = "/ws") {
    fd_ = connect_loopback(port);
    if (fd_ < 0) return;
    const std::string req = "GET " + path +
                            " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
                            "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                            "Sec-WebSocket-Version: 13\r\n\r\n";
    send_all(fd_, req.data(), req.size());
    std::string head;
    char c;
    while (head.find("\r\n\r\n") == std::string::npos && ::recv(fd_, &c, 1, 0) == 1) head += c;
    ok_ = head.rfind("HTTP/1.1 101", 0) == 0;
  }
  ~WsClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  bool ok() const { return ok_; }
  int fd() const { return fd_; }

  /// Sends one masked frame (FIN set unless `more`), opcode 1 = text by default.
  bool send(const std::string& payload, int opcode = 1, bool more = false) {
    std::vector<std::uint8_t> f;
    f.push_back(static_cast<std::uint8_t>((more ? 0x00 : 0x80) | opcode));
    const std::size_t n = payload.size();
    if (n < 126) {
      f.push_back(static_cast<std::uint8_t>(0x80 | n));
    } else if (n < 65536) {
      f.push_back(0x80 | 126);
      f.push_back(static_cast<std::uint8_t>(n >> 8));
      f.push_back(static_cast<std::uint8_t>(n));
    } else {
      f.push_back(0x80 | 127);
      for (int i = 7; i >= 0; --i) f.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
    }
    const std::uint8_t mask[4] = {0x12, 0x34, 0x56, 0x78};
    f.insert(f.end(), mask, mask + 4);
    for (std::size_t i = 0; i < n; ++i)
      f.push_back(static_cast<std::uint8_t>(payload[i]) ^ mask[i % 4]);
    return send_all(fd_, f.data(), f.size());
  }

  /// The next message, or empty after `timeout` or on a closed connection.
  std::optional<WsMessage> receive(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::uint8_t h[2];
    if (!read_exact(h, 2, deadline)) return std::nullopt;
    WsMessage m;
    m.opcode = h[0] & 0x0f;
    std::uint64_t n = h[1] & 0x7f;
    if (n == 126) {
      std::uint8_t e[2];
      if (!read_exact(e, 2, deadline)) return std::nullopt;
      n = (std::uint64_t(e[0]) << 8) | e[1];
    } else if (n == 127) {
      std::uint8_t e[8];
      if (!read_exact(e, 8, deadline)) return std::nullopt;
      n = 0;
      for (int i = 0; i < 8; ++i) n = (n << 8) | e[i];
    }
    m.data.resize(n);
    if (n && !read_exact(reinterpret_cast<std::uint8_t*>(m.data.data()), n, deadline))
      return std::nullopt;
    return m;
  }

 private:
  bool read_exact(std::uint8_t* p, std::size_t n, std::chrono::steady_clock::time_point deadline) {
    while (n > 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd pfd{fd_, POLLIN, 0};
      if (::poll(&pfd, 1, static_cast<int>(left.count())) <= 0) return false;
      const ssize_t k = ::recv(fd_, p, n, 0);
      if (k <= 0) return false;
      p += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }

  int fd_ = -1;
  bool ok_ = false;
};

}  // namespace corniche::http::testing
