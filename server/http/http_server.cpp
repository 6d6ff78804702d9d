#include "server/http/http_server.hpp"

#include <civetweb.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "server/http/static_files.hpp"

namespace corniche::http {
namespace {

using Clock = std::chrono::steady_clock;

void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// civetweb is initialised once per process and never torn down (other servers may live on).
void init_civetweb_once() {
  static const bool done = [] {
    mg_init_library(MG_FEATURES_WEBSOCKET);
    return true;
  }();
  (void)done;
}

}  // namespace

Frame make_frame(std::uint64_t seq, double capture_ms, std::uint64_t step,
                 const std::vector<std::uint8_t>& jpeg) {
  Frame f;
  f.seq = seq;
  f.capture_ms = capture_ms;
  f.step = step;
  f.message.resize(32 + jpeg.size());
  std::uint8_t* h = f.message.data();
  std::memcpy(h, "CJPG", 4);
  put_u32(h + 4, 32);
  put_u64(h + 8, seq);
  std::uint64_t bits;
  std::memcpy(&bits, &capture_ms, sizeof bits);
  put_u64(h + 16, bits);
  put_u64(h + 24, step);
  std::memcpy(h + 32, jpeg.data(), jpeg.size());
  return f;
}

// One WebSocket client: what is waiting to be sent to it, and the thread that sends it.
struct Session {
  ClientId id = 0;
  mg_connection* conn = nullptr;
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<std::string> outbox;            // reliable, in order
  std::shared_ptr<const std::string> state;  // latest-wins
  std::shared_ptr<const Frame> frame;        // latest-wins, gated by the ack
  bool awaiting_ack = false;
  Clock::time_point frame_sent_at;
  bool closing = false;
  bool peer_gone = false;  // civetweb is closing the connection: write nothing more
  std::string partial;     // a fragmented message being reassembled (civetweb thread only)
  std::thread sender;
};

struct HttpServer::Impl {
  HttpOptions options;
  std::filesystem::path root;
  MessageHandler on_message;
  JoinHandler on_join;
  mg_context* ctx = nullptr;
  int port = 0;

  mutable std::mutex sessions_mutex;
  std::map<ClientId, std::shared_ptr<Session>> sessions;
  std::atomic<ClientId> next_id{1};
  std::atomic<std::uint64_t> frames_sent{0}, frames_skipped{0}, received{0}, rejected{0};

  std::shared_ptr<Session> find(ClientId id) const {
    std::lock_guard lock(sessions_mutex);
    auto it = sessions.find(id);
    return it == sessions.end() ? nullptr : it->second;
  }

  std::vector<std::shared_ptr<Session>> all() const {
    std::lock_guard lock(sessions_mutex);
    std::vector<std::shared_ptr<Session>> out;
    out.reserve(sessions.size());
    for (auto& [id, s] : sessions) out.push_back(s);
    return out;
  }

  bool enqueue(Session& s, std::string text) {
    std::lock_guard lock(s.mutex);
    if (s.closing) return false;
    if (s.outbox.size() >= options.max_queued_messages) {
      // The client reads nothing: drop it rather than grow without bound.
      s.closing = true;
      s.wake.notify_one();
      return false;
    }
    s.outbox.push_back(std::move(text));
    s.wake.notify_one();
    return true;
  }

  void sender_loop(Session& s) {
    const auto ack_timeout = std::chrono::milliseconds(options.frame_ack_timeout_ms);
    for (;;) {
      std::string text;
      std::shared_ptr<const std::string> state;
      std::shared_ptr<const Frame> frame;
      {
        std::unique_lock lock(s.mutex);
        auto ready = [&] {
          if (s.awaiting_ack && Clock::now() - s.frame_sent_at > ack_timeout)
            s.awaiting_ack = false;
          return s.closing || !s.outbox.empty() || s.state || (s.frame && !s.awaiting_ack);
        };
        while (!ready()) s.wake.wait_for(lock, std::chrono::milliseconds(100));
        if (s.closing) break;
        if (!s.outbox.empty()) {
          text = std::move(s.outbox.front());
          s.outbox.pop_front();
        } else if (s.state) {
          state = std::move(s.state);
        } else {
          frame = std::move(s.frame);
          s.awaiting_ack = true;
          s.frame_sent_at = Clock::now();
        }
      }
      int rc = 1;
      if (state) {
        rc = mg_websocket_write(s.conn, MG_WEBSOCKET_OPCODE_TEXT, state->data(), state->size());
      } else if (frame) {
        rc = mg_websocket_write(s.conn, MG_WEBSOCKET_OPCODE_BINARY,
                                reinterpret_cast<const char*>(frame->message.data()),
                                frame->message.size());
        if (rc > 0) ++frames_sent;
      } else {
        rc = mg_websocket_write(s.conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
      }
      if (rc <= 0) return;  // the connection is gone; civetweb calls the close handler
    }
    // Closed from our side (shutdown, or a client that reads nothing): say goodbye.
    std::lock_guard lock(s.mutex);
    if (!s.peer_gone) {
      const char status[2] = {static_cast<char>(1001 >> 8), static_cast<char>(1001 & 0xff)};
      mg_websocket_write(s.conn, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, status, 2);
    }
  }

  void close_session(const mg_connection* conn) {
    auto* raw = static_cast<Session*>(mg_get_user_connection_data(conn));
    if (!raw) return;
    std::shared_ptr<Session> s;
    {
      std::lock_guard lock(sessions_mutex);
      auto it = sessions.find(raw->id);
      if (it == sessions.end()) return;
      s = it->second;
      sessions.erase(it);
    }
    {
      std::lock_guard lock(s->mutex);
      s->closing = true;
      s->peer_gone = true;
      s->wake.notify_one();
    }
    if (s->sender.joinable()) s->sender.join();
  }

  // Sends one JSON error straight into the client's queue (transport-level rejections).
  void reject(Session& s, const char* code, const std::string& message) {
    ++rejected;
    enqueue(s, std::string("{\"type\":\"error\",\"code\":\"") + code + "\",\"message\":\"" +
                   message + "\"}");
  }

  int on_data(mg_connection* conn, int flags, char* data, std::size_t len) {
    auto* s = static_cast<Session*>(mg_get_user_connection_data(conn));
    if (!s) return 0;
    const int opcode = flags & 0x0f;
    const bool fin = (flags & 0x80) != 0;
    switch (opcode) {
      case MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE:
        return 0;
      case MG_WEBSOCKET_OPCODE_PING:
      case MG_WEBSOCKET_OPCODE_PONG:
        return 1;
      case MG_WEBSOCKET_OPCODE_BINARY:
        s->partial.clear();
        reject(*s, "binary_not_accepted", "the server accepts JSON text messages only");
        return 1;
      case MG_WEBSOCKET_OPCODE_TEXT:
        s->partial.clear();
        [[fallthrough]];
      case MG_WEBSOCKET_OPCODE_CONTINUATION:
        if (s->partial.size() + len > options.max_message_bytes) {
          // Drop the message (and the rest of its fragments); the connection stays usable.
          s->partial.assign(options.max_message_bytes + 1, ' ');
          if (fin) {
            s->partial.clear();
            reject(*s, "too_large",
                   "message longer than " + std::to_string(options.max_message_bytes) + " bytes");
          }
          return 1;
        }
        s->partial.append(data, len);
        if (fin) {
          ++received;
          on_message(s->id, s->partial);
          s->partial.clear();
        }
        return 1;
      default:
        reject(*s, "bad_frame", "unknown WebSocket opcode");
        return 1;
    }
  }

  int on_request(mg_connection* conn) {
    const mg_request_info* ri = mg_get_request_info(conn);
    const std::string method = ri->request_method ? ri->request_method : "";
    if (method != "GET" && method != "HEAD") {
      mg_send_http_error(conn, 405, "%s", "Only GET and HEAD are served.\n");
      return 405;
    }
    // local_uri_raw is decoded but not yet cleaned of dot segments: check that form.
    const char* raw = ri->local_uri_raw ? ri->local_uri_raw : ri->local_uri;
    const StaticLookup found = resolve_static(root, raw ? raw : "");
    if (found.status == StaticStatus::Refused) {
      mg_send_http_error(conn, 403, "%s", "Forbidden: the path leaves the web root.\n");
      return 403;
    }
    if (found.status == StaticStatus::NotFound) {
      mg_send_http_error(conn, 404, "%s", "Not found.\n");
      return 404;
    }
    mg_send_mime_file2(conn, found.file.c_str(), mime_type(found.file),
                       "Cache-Control: no-cache\r\nX-Content-Type-Options: nosniff\r\n");
    return 200;
  }

  static Impl& self(void* cbdata) { return *static_cast<Impl*>(cbdata); }
};

HttpServer::HttpServer(HttpOptions options, MessageHandler on_message, JoinHandler on_join)
    : impl_(std::make_unique<Impl>()) {
  init_civetweb_once();
  Impl& d = *impl_;
  d.options = std::move(options);
  d.on_message = std::move(on_message);
  d.on_join = std::move(on_join);
  std::error_code ec;
  d.root = std::filesystem::canonical(d.options.web_root, ec);
  if (ec || !std::filesystem::is_directory(d.root))
    throw HttpError("http: web root " + d.options.web_root.string() + " is not a folder");
  if (d.options.port < 0 || d.options.port > 65535)
    throw HttpError("http: port " + std::to_string(d.options.port) + " outside [0, 65535]");

  const bool v6 = d.options.bind_address.find(':') != std::string::npos;
  const std::string listen = (v6 ? "[" + d.options.bind_address + "]" : d.options.bind_address) +
                             ":" + std::to_string(d.options.port);
  // Each WebSocket holds a worker thread for its lifetime; keep a few more for plain requests.
  // tcp_nodelay: civetweb writes a frame header and its payload separately; with Nagle the
  // payload waits for the delayed ACK of the header (about 40 ms on loopback).
  const std::string threads = std::to_string(d.options.max_clients + 6);
  const char* opts[] = {"listening_ports",
                        listen.c_str(),
                        "num_threads",
                        threads.c_str(),
                        "enable_keep_alive",
                        "yes",
                        "websocket_timeout_ms",
                        "3600000",
                        "tcp_nodelay",
                        "1",
                        "request_timeout_ms",
                        "10000",
                        nullptr};
  mg_callbacks callbacks{};
  mg_init_data init{};
  init.callbacks = &callbacks;
  init.user_data = &d;
  init.configuration_options = opts;
  char error_text[256] = {};
  mg_error_data error{};
  error.text = error_text;
  error.text_buffer_size = sizeof error_text;
  d.ctx = mg_start2(&init, &error);
  if (!d.ctx)
    throw HttpError("http: cannot listen on " + listen + ": " +
                    (error_text[0] ? error_text : "civetweb failed to start"));

  mg_set_request_handler(
      d.ctx, "/", [](mg_connection* c, void* cb) { return Impl::self(cb).on_request(c); }, &d);
  mg_set_websocket_handler(
      d.ctx, "/ws",
      [](const mg_connection*, void* cb) -> int {
        Impl& d = Impl::self(cb);
        std::lock_guard lock(d.sessions_mutex);
        return static_cast<int>(d.sessions.size()) >= d.options.max_clients ? 1 : 0;
      },
      [](mg_connection* c, void* cb) {
        Impl& d = Impl::self(cb);
        auto s = std::make_shared<Session>();
        s->id = d.next_id++;
        s->conn = c;
        mg_set_user_connection_data(c, s.get());
        {
          std::lock_guard lock(d.sessions_mutex);
          d.sessions.emplace(s->id, s);
        }
        s->sender = std::thread([&d, raw = s.get()] { d.sender_loop(*raw); });
        if (d.on_join) d.on_join(s->id);
      },
      [](mg_connection* c, int flags, char* data, std::size_t len, void* cb) {
        return Impl::self(cb).on_data(c, flags, data, len);
      },
      [](const mg_connection* c, void* cb) { Impl::self(cb).close_session(c); }, &d);

  mg_server_port ports[4] = {};
  const int n = mg_get_server_ports(d.ctx, 4, ports);
  d.port = n > 0 ? ports[0].port : d.options.port;
}

HttpServer::~HttpServer() {
  // mg_stop closes every connection, which runs the close handler (joining each sender).
  for (auto& s : impl_->all()) {
    std::lock_guard lock(s->mutex);
    s->closing = true;
    s->wake.notify_one();
  }
  mg_stop(impl_->ctx);
}

int HttpServer::port() const {
  return impl_->port;
}

void HttpServer::publish_frame(std::shared_ptr<const Frame> frame) {
  for (auto& s : impl_->all()) {
    std::lock_guard lock(s->mutex);
    if (s->frame) ++impl_->frames_skipped;
    s->frame = frame;
    s->wake.notify_one();
  }
}

void HttpServer::publish_state(std::shared_ptr<const std::string> json) {
  for (auto& s : impl_->all()) {
    std::lock_guard lock(s->mutex);
    s->state = json;
    s->wake.notify_one();
  }
}

void HttpServer::broadcast(const std::string& json) {
  for (auto& s : impl_->all()) impl_->enqueue(*s, json);
}

bool HttpServer::send(ClientId client, std::string json) {
  auto s = impl_->find(client);
  return s && impl_->enqueue(*s, std::move(json));
}

void HttpServer::frame_acknowledged(ClientId client) {
  if (auto s = impl_->find(client)) {
    std::lock_guard lock(s->mutex);
    s->awaiting_ack = false;
    s->wake.notify_one();
  }
}

HttpStats HttpServer::stats() const {
  HttpStats st;
  st.frames_sent = impl_->frames_sent;
  st.frames_skipped = impl_->frames_skipped;
  st.messages_received = impl_->received;
  st.messages_rejected = impl_->rejected;
  std::lock_guard lock(impl_->sessions_mutex);
  st.clients = impl_->sessions.size();
  return st;
}

}  // namespace corniche::http
