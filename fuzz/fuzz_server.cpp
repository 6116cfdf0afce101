// fuzz_server.cpp: the viewer server's request handler on any bytes, without sockets: the bytes
// are split into pipelined requests exactly as a connection splits them (parse_http_request),
// and each is answered by ViewerServer::respond on a small map with a short search budget.
#include <memory>

#include "fuzz_common.hpp"
#include "taut/io/json.hpp"
#include "viewer/server.hpp"
#include "viewer/server_http.hpp"

namespace {

const taut::viewer::ViewerServer& server() {
  static const auto s = [] {
    taut::viewer::ServeLimits limits;
    limits.max_time_limit_ms = 20;
    limits.max_k = 50;
    limits.max_memory_mb = 2;
    auto graph = std::make_shared<const taut::TangentGraph>(
        taut::TangentGraph::build(taut::fuzz::fixed_grid(2)));
    return std::make_unique<taut::viewer::ViewerServer>(
        graph, taut::viewer::ServedMap{"fuzz.map", {}, 1}, limits);
  }();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace taut;
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const viewer::HttpLimits limits;
  for (int n = 0; n < 16 && !bytes.empty(); ++n) {
    viewer::HttpRequest req;
    const viewer::HttpParse p = viewer::parse_http_request(bytes, limits, req);
    if (p.state == viewer::HttpParse::State::incomplete) break;
    if (p.state == viewer::HttpParse::State::error) {
      fuzz::require(p.status >= 400 && p.status <= 505, "parse error without a 4xx/5xx status");
      fuzz::require(!p.message.empty() && p.message.find('\n') == std::string::npos,
                    "parse error message empty or on several lines");
      break;
    }
    fuzz::require(p.consumed > 0 && p.consumed <= bytes.size(), "consumed outside the buffer");
    const viewer::HttpResponse r = server().respond(req);
    fuzz::require(r.status == 200 || (r.status >= 400 && r.status <= 503), "unexpected status");
    const std::string head = r.head();
    fuzz::require(head.rfind("HTTP/1.1 ", 0) == 0 && head.size() >= 4 &&
                      head.compare(head.size() - 4, 4, "\r\n\r\n") == 0,
                  "malformed response head");
    fuzz::require(head.find("\r\n\r\n") == head.size() - 4, "an empty line inside the head");
    if (r.status >= 400) {
      // Every error is one JSON object with an "error" string, whatever the request held.
      const io::Json j = io::Json::parse(r.body_view());
      fuzz::require(j.is_object() && j.contains("error") && j["error"].is_string(),
                    "error body is not {\"error\": ...}");
    }
    if (req.method == "HEAD") fuzz::require(!r.send_body, "a HEAD answer with a body");
    bytes.remove_prefix(p.consumed);
  }
  return 0;
}
