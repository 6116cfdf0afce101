// transport.cpp: the viewer server's transport (docs/viewer.md, "Safety limits"): the event loop
// that reads requests on one thread and writes answers without blocking, the bounded pool of
// workers that run the searches, and binding, listening and stopping.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "server_impl.hpp"

namespace taut::viewer {

void ViewerServer::Impl::wake() const {
  const uint64_t one = 1;
  if (wake_fd >= 0) {
    [[maybe_unused]] const ssize_t n = ::write(wake_fd, &one, sizeof one);
  }
}

void ViewerServer::Impl::worker() {
  while (true) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(pool_mutex);
      pool_cv.wait(lock, [&] { return pool_quit || !queue.empty(); });
      if (queue.empty()) return;
      job = std::move(queue.front());
      queue.pop_front();
      job->started = Clock::now();
      running.push_back(job);
    }
    try {
      int cancelled = 0;
      if (job->cancel) {
        cancelled = 1;
      } else {
        counters.searches++;
        job->response = search(job->request, job->svg, &job->cancel, &cancelled);
      }
      if (cancelled) {
        const auto why = CancelReason(job->reason.load());
        if (why == CancelReason::busy) {
          job->response = error_response(
              503,
              "server busy: the longest searches are cut so that short ones are answered; "
              "try again, or ask for less (a smaller k, a time_limit)");
          job->response.headers.emplace_back("Retry-After", "1");
        } else {
          job->response = error_response(503, "the server is stopping");
          job->response.close = true;
        }
      }
    } catch (const std::bad_alloc&) {
      job->response = error_response(503, "out of memory for this request");
    } catch (const std::exception&) {
      job->response = error_response(500, "internal error while answering this request");
    }
    if (job->close) job->response.close = true;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      running.erase(std::find(running.begin(), running.end(), job));
      done.push_back(std::move(job));
    }
    wake();
  }
}

void ViewerServer::Impl::serve_loop() {
  std::vector<std::thread> workers;
  for (int i = 0; i < limits.threads; ++i) workers.emplace_back([this] { worker(); });

  std::unordered_map<uint64_t, Conn> conns;
  uint64_t next_id = 1;
  bool draining = false;  // stop() was called: no new connections, cancelled searches answered
  Clock::time_point drain_deadline;
  Clock::time_point accept_pause_until;
  const auto ms = [](int n) { return std::chrono::milliseconds(n); };

  const auto close_conn = [&](uint64_t id) {
    const auto it = conns.find(id);
    if (it == conns.end()) return;
    if (it->second.job) it->second.job->cancel_for(CancelReason::client_gone);
    ::close(it->second.fd);
    conns.erase(it);
    counters.connections = conns.size();
  };
  // The answer goes out from the event loop, never blocking it.
  const auto start_write = [&](Conn& c, HttpResponse&& r) {
    c.close_after = r.close || draining;
    r.close = c.close_after;
    c.out_head = r.head();
    c.out_body = r.send_body ? r.body : nullptr;
    c.out_pos = 0;
    c.state = Conn::State::writing;
    const size_t bytes = c.out_head.size() + (c.out_body ? c.out_body->size() : 0);
    c.write_deadline = Clock::now() + std::chrono::seconds(limits.io_timeout_s) +
                       std::chrono::milliseconds(bytes / 1024 * 1000 / 1024);
  };
  const auto reset_scan = [](Conn& c) {
    c.scanned = c.line_start = c.lines = 0;
    c.head_done = false;
  };

  // Parses what `c` holds; answers at once or hands a search to the pool.
  const auto try_parse = [&](Conn& c) {
    while (c.state == Conn::State::reading && !c.in.empty()) {
      // Look for the empty line ending the headers in the new bytes only; parse when it is
      // there or a bound is crossed, so a request sent a byte at a time costs linear time.
      bool breach = c.in.size() > http.max_buffer();
      while (!c.head_done && c.scanned < c.in.size()) {
        const size_t nl = c.in.find('\n', c.scanned);
        if (nl == std::string::npos) {
          c.scanned = c.in.size();
          break;
        }
        const size_t len = nl - c.line_start - (nl > c.line_start && c.in[nl - 1] == '\r');
        if (len == 0 && c.lines > 0) c.head_done = true;
        if (len > 0) ++c.lines;
        c.line_start = c.scanned = nl + 1;
      }
      const size_t partial = c.in.size() - c.line_start;
      breach = breach || c.lines > http.max_headers + 1 ||
               partial > std::max(http.max_request_line, http.max_header_line) + 1 ||
               c.line_start > http.max_request_line + http.max_header_bytes + 4;
      if (!c.head_done && !breach) return;
      HttpRequest req;
      const HttpParse p = parse_http_request(c.in, http, req);
      if (p.state == HttpParse::State::incomplete) {
        if (!breach) return;  // the body is still coming
        start_write(c, error_response(431, "request headers too large"));
        c.close_after = true;
        return;
      }
      counters.requests++;
      if (p.state == HttpParse::State::error) {
        HttpResponse r = error_response(p.status, p.message);
        r.close = true;  // the framing is lost: nothing after this request can be trusted
        start_write(c, std::move(r));
        return;
      }
      c.in.erase(0, p.consumed);
      reset_scan(c);
      Routed routed = route(req);
      routed.response.close = routed.response.close || !req.keep_alive;
      if (req.method == "HEAD") routed.response.send_body = false;
      if (!routed.search) {
        start_write(c, std::move(routed.response));
        return;
      }
      auto job = std::make_shared<Job>();
      job->conn = c.id;
      job->request = std::move(routed.request);
      job->svg = routed.svg;
      job->close = !req.keep_alive;
      job->received = Clock::now();
      {
        std::lock_guard<std::mutex> lock(pool_mutex);
        if (queue.size() >= limits.max_queue) {
          job.reset();
        } else {
          queue.push_back(job);
        }
      }
      if (!job) {
        counters.queue_full++;
        HttpResponse r = error_response(503, "server busy: " + std::to_string(limits.max_queue) +
                                                 " searches are waiting already; try again");
        r.headers.emplace_back("Retry-After", "1");
        r.close = !req.keep_alive;
        start_write(c, std::move(r));
        return;
      }
      pool_cv.notify_one();
      c.job = std::move(job);
      c.state = Conn::State::busy;
      return;
    }
  };

  const auto begin_drain = [&] {
    draining = true;
    drain_deadline = Clock::now() + ms(limits.stop_grace_ms);
    if (listen_fd >= 0) {
      ::close(listen_fd);
      listen_fd = -1;
    }
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      for (auto& j : queue) j->cancel_for(CancelReason::stopping);
      for (auto& j : running) j->cancel_for(CancelReason::stopping);
    }
    std::vector<uint64_t> idle;
    for (auto& [id, c] : conns)
      if (c.state == Conn::State::reading || c.state == Conn::State::closing) idle.push_back(id);
    for (const uint64_t id : idle) close_conn(id);
  };

  std::vector<pollfd> fds;
  std::vector<uint64_t> ids;
  char buf[16384];
  while (true) {
    if (stop_requested && !draining) begin_drain();
    if (draining) {
      if (conns.empty() || Clock::now() >= drain_deadline) break;
    }
    const auto now = Clock::now();

    // ---- the wait: every connection's events, and the nearest deadline ----
    fds.clear();
    ids.clear();
    fds.push_back({wake_fd, POLLIN, 0});
    ids.push_back(0);
    const bool accepting = listen_fd >= 0 && now >= accept_pause_until;
    if (accepting) {
      fds.push_back({listen_fd, POLLIN, 0});
      ids.push_back(0);
    }
    Clock::time_point next = now + ms(1000);
    for (auto& [id, c] : conns) {
      short ev = 0;
      Clock::time_point d = next;
      switch (c.state) {
        case Conn::State::reading:
          ev = POLLIN;
          d = c.in.empty() ? c.since + ms(limits.idle_timeout_ms)
                           : c.first_byte + ms(limits.request_timeout_ms);
          break;
        case Conn::State::busy:
          ev = POLLRDHUP;  // only the client's leaving: a pipelined request waits in the kernel
          break;
        case Conn::State::writing:
          ev = POLLOUT;
          d = c.write_deadline;
          break;
        case Conn::State::closing:
          ev = POLLIN;
          d = c.close_deadline;
          break;
      }
      next = std::min(next, d);
      fds.push_back({c.fd, ev, 0});
      ids.push_back(id);
    }
    bool searches_running;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      searches_running = !running.empty();
    }
    if (searches_running) next = std::min(next, now + ms(std::max(1, limits.long_search_ms / 4)));
    if (draining) next = std::min(next, drain_deadline);
    if (!accepting && listen_fd >= 0) next = std::min(next, accept_pause_until);
    const int timeout = int(std::clamp<long long>(
        std::chrono::duration_cast<std::chrono::milliseconds>(next - now).count() + 1, 0, 1000));
    const int n = ::poll(fds.data(), fds.size(), timeout);
    if (n < 0 && errno != EINTR) break;

    // ---- finished searches: their answers go out ----
    if (fds[0].revents & POLLIN) {
      uint64_t v = 0;
      [[maybe_unused]] const ssize_t r = ::read(wake_fd, &v, sizeof v);
    }
    std::vector<std::shared_ptr<Job>> finished;
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      finished.swap(done);
    }
    for (auto& job : finished) {
      const auto it = conns.find(job->conn);
      if (it == conns.end() || it->second.job != job) continue;  // the client went away
      it->second.job.reset();
      start_write(it->second, std::move(job->response));
    }

    // ---- new connections; at the cap the most idle one makes room ----
    if (accepting && (fds[1].revents & POLLIN)) {
      for (int i = 0; i < 64; ++i) {
        const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
          if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM)
            accept_pause_until = Clock::now() + ms(100);  // out of descriptors: wait a little
          break;
        }
        counters.accepted++;
        if (conns.size() >= limits.max_connections) {
          uint64_t victim = 0;
          std::pair<bool, Clock::time_point> best{true, Clock::time_point::max()};
          for (auto& [id, c] : conns) {
            if (c.state != Conn::State::reading && c.state != Conn::State::closing) continue;
            // Idle ones (no byte of a request) first, then the one whose request began first.
            const std::pair<bool, Clock::time_point> key{!c.in.empty(),
                                                         c.in.empty() ? c.since : c.first_byte};
            if (key < best) best = key, victim = id;
          }
          if (victim == 0) {
            HttpResponse r = error_response(503, "server busy: too many connections");
            r.headers.emplace_back("Retry-After", "1");
            r.close = true;
            const std::string bytes = r.head() + *r.body;
            [[maybe_unused]] const ssize_t w = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
            ::close(fd);
            counters.queue_full++;
            continue;
          }
          close_conn(victim);
          counters.evicted++;
        }
        const int one = 1;
        setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        Conn c;
        c.fd = fd;
        c.id = next_id++;
        c.since = Clock::now();
        conns.emplace(c.id, std::move(c));
        counters.connections = conns.size();
      }
    }

    // ---- each connection's events ----
    for (size_t i = accepting ? 2 : 1; i < fds.size(); ++i) {
      const short re = fds[i].revents;
      if (re == 0) continue;
      const auto it = conns.find(ids[i]);
      if (it == conns.end()) continue;
      Conn& c = it->second;
      if (c.state == Conn::State::busy) {
        // The client closed (or reset) the connection while its search runs: cancel it.
        if (re & (POLLRDHUP | POLLHUP | POLLERR)) {
          counters.abandoned++;
          close_conn(c.id);
        }
        continue;
      }
      if (c.state == Conn::State::reading || c.state == Conn::State::closing) {
        if (!(re & (POLLIN | POLLRDHUP | POLLHUP | POLLERR))) continue;
        bool gone = false;
        for (int reads = 0; reads < 4; ++reads) {
          const size_t room =
              c.state == Conn::State::closing
                  ? sizeof buf
                  : std::min(sizeof buf,
                             http.max_buffer() + 1 - std::min(c.in.size(), http.max_buffer()));
          if (room == 0) break;
          const ssize_t r = ::recv(c.fd, buf, room, 0);
          if (r == 0 || (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
            gone = true;
            break;
          }
          if (r < 0) break;
          if (c.state == Conn::State::closing) {
            c.drained += size_t(r);
            if (c.drained > (1u << 20)) gone = true;
            continue;
          }
          if (c.in.empty()) c.first_byte = Clock::now();
          c.in.append(buf, size_t(r));
          if (size_t(r) < room) break;
        }
        if (gone) {
          close_conn(c.id);
          continue;
        }
        if (c.state == Conn::State::reading) try_parse(c);
        if (c.state != Conn::State::writing) continue;
      }
      if (c.state == Conn::State::writing) {
        if (re & (POLLHUP | POLLERR)) {
          close_conn(c.id);
          continue;
        }
        bool failed = false;
        while (true) {
          const std::string_view body = c.out_body ? std::string_view(*c.out_body) : "";
          const size_t total = c.out_head.size() + body.size();
          if (c.out_pos >= total) break;
          iovec iov[2];
          int cnt = 0;
          if (c.out_pos < c.out_head.size()) {
            iov[cnt++] = {const_cast<char*>(c.out_head.data()) + c.out_pos,
                          c.out_head.size() - c.out_pos};
            if (!body.empty()) iov[cnt++] = {const_cast<char*>(body.data()), body.size()};
          } else {
            const size_t off = c.out_pos - c.out_head.size();
            iov[cnt++] = {const_cast<char*>(body.data()) + off, body.size() - off};
          }
          msghdr msg{};
          msg.msg_iov = iov;
          msg.msg_iovlen = size_t(cnt);
          const ssize_t w = ::sendmsg(c.fd, &msg, MSG_NOSIGNAL);
          if (w < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
            failed = true;
            break;
          }
          c.out_pos += size_t(w);
        }
        if (failed) {
          close_conn(c.id);
          continue;
        }
        const size_t total = c.out_head.size() + (c.out_body ? c.out_body->size() : 0);
        if (c.out_pos < total) continue;
        c.out_head.clear();
        c.out_body.reset();
        if (c.close_after) {
          // Close gently: stop sending, then drop what the client still sends for a moment, so
          // the kernel does not reset the connection before the client has read the answer.
          ::shutdown(c.fd, SHUT_WR);
          c.state = Conn::State::closing;
          c.close_deadline = Clock::now() + ms(1000);
          c.in.clear();
          continue;
        }
        c.state = Conn::State::reading;
        c.since = Clock::now();
        if (!c.in.empty()) c.first_byte = c.since;  // a pipelined request, read already
        try_parse(c);
      }
    }

    // ---- deadlines ----
    const auto t = Clock::now();
    std::vector<uint64_t> expired;
    std::vector<uint64_t> too_slow;
    for (auto& [id, c] : conns) {
      switch (c.state) {
        case Conn::State::reading:
          if (c.in.empty() ? t >= c.since + ms(limits.idle_timeout_ms)
                           : t >= c.first_byte + ms(limits.request_timeout_ms)) {
            (c.in.empty() ? expired : too_slow).push_back(id);
          }
          break;
        case Conn::State::writing:
          if (t >= c.write_deadline) expired.push_back(id);
          break;
        case Conn::State::closing:
          if (t >= c.close_deadline) expired.push_back(id);
          break;
        case Conn::State::busy:
          break;
      }
    }
    for (const uint64_t id : expired) {
      const auto it = conns.find(id);
      if (it != conns.end() && it->second.state != Conn::State::closing &&
          it->second.state != Conn::State::reading)
        counters.timed_out++;
      close_conn(id);
    }
    for (const uint64_t id : too_slow) {
      counters.timed_out++;
      Conn& c = conns.at(id);
      HttpResponse r = error_response(408, "the request did not arrive within " +
                                               std::to_string(limits.request_timeout_ms) + " ms");
      r.close = true;
      c.in.clear();
      start_write(c, std::move(r));
    }

    // ---- long searches beyond their share of the workers are cut ----
    {
      std::lock_guard<std::mutex> lock(pool_mutex);
      std::vector<Job*> long_ones;
      for (auto& j : running)
        if (!j->cancel && t - j->started > ms(limits.long_search_ms)) long_ones.push_back(j.get());
      // Only while others wait: with nobody queued, every worker may run a long search.
      const size_t allowed = size_t(std::max(1, limits.threads - reserved));
      if (!queue.empty() && long_ones.size() > allowed) {
        std::sort(long_ones.begin(), long_ones.end(),
                  [](const Job* a, const Job* b) { return a->started > b->started; });
        for (size_t k = 0; k < long_ones.size() - allowed; ++k) {
          long_ones[k]->cancel_for(CancelReason::busy);
          counters.busy++;
        }
      }
    }
  }

  // ---- stopped: cancel what is left, close everything, wait for the workers ----
  {
    std::lock_guard<std::mutex> lock(pool_mutex);
    pool_quit = true;
    for (auto& j : queue) j->cancel_for(CancelReason::stopping);
    for (auto& j : running) j->cancel_for(CancelReason::stopping);
  }
  pool_cv.notify_all();
  for (auto& [id, c] : conns) ::close(c.fd);
  conns.clear();
  counters.connections = 0;
  for (auto& w : workers) w.join();
  std::lock_guard<std::mutex> lock(pool_mutex);
  queue.clear();
  done.clear();
  if (listen_fd >= 0) {
    ::close(listen_fd);
    listen_fd = -1;
  }
}

int ViewerServer::bind(const std::string& host, int port) {
  if (port < 0 || port > 65535)
    throw std::runtime_error("port must be in 0..65535, found " + std::to_string(port));
  if (host.empty())
    throw std::runtime_error(
        "the host to listen on is empty (use 127.0.0.1, ::1, or an address of this machine)");
  if (impl_->listen_fd >= 0) throw std::runtime_error("the server is bound already");
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string h = host.size() >= 2 && host.front() == '[' && host.back() == ']'
                            ? host.substr(1, host.size() - 2)
                            : host;
  if (::getaddrinfo(h.c_str(), std::to_string(port).c_str(), &hints, &found) != 0 || !found)
    throw std::runtime_error("cannot listen on " + host + ": not an address of this machine");
  int fd = -1;
  for (addrinfo* a = found; a && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR only, so a restart can rebind at once; no SO_REUSEPORT, which would let a
    // second server share a busy port silently (and split the requests).
    const int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 128) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ::freeaddrinfo(found);
  if (fd < 0)
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) +
                             " (address in use or not available)");
  sockaddr_storage ss{};
  socklen_t len = sizeof ss;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len);
  const int bound = ss.ss_family == AF_INET6
                        ? ntohs(reinterpret_cast<sockaddr_in6*>(&ss)->sin6_port)
                        : ntohs(reinterpret_cast<sockaddr_in*>(&ss)->sin_port);
  impl_->listen_fd = fd;
  impl_->loopback_only = loopback_name(host);
  return bound;
}

bool ViewerServer::listen() {
  {
    std::lock_guard<std::mutex> lock(impl_->run_mutex);
    if (impl_->stopping || impl_->listening || impl_->listen_fd < 0) return false;
    impl_->listening = true;
  }
  impl_->serve_loop();
  return true;
}

void ViewerServer::stop() {
  {
    std::lock_guard<std::mutex> lock(impl_->run_mutex);
    impl_->stopping = true;
  }
  impl_->stop_requested = true;
  impl_->wake();
}

}  // namespace taut::viewer
