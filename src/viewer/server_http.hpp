// viewer/server_http.hpp: the viewer server's HTTP/1.1 layer (docs/viewer.md, "Safety limits"):
// framing and parsing one request from bytes with every size bounded, decoding its target, and
// the head of a response. No sockets here: the fuzz target (fuzz/fuzz_server.cpp) and the tests
// feed bytes directly.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace taut::viewer {

/// @brief The bounds on one request's bytes; each is checked before the bytes are kept.
struct HttpLimits {
  size_t max_request_line = 8192;   ///< the request line (414 beyond)
  size_t max_header_line = 8192;    ///< one header line (431 beyond)
  size_t max_headers = 64;          ///< number of header lines (431 beyond)
  size_t max_header_bytes = 16384;  ///< all header lines together (431 beyond)
  size_t max_body = 4096;           ///< Content-Length (413 beyond; the API takes no body)
  size_t max_params = 256;          ///< query parameters (400 beyond)
  /// The most bytes a connection ever buffers for one request (and what follows it).
  size_t max_buffer() const { return max_request_line + max_header_bytes + max_body + 64; }
};

/// @brief One parsed request. Header names are lower-case; values have their spaces trimmed.
struct HttpRequest {
  std::string method;  ///< as sent ("GET", "HEAD", ...)
  std::string target;  ///< as sent: path and query, still percent-encoded
  int minor = 1;       ///< HTTP/1.minor
  std::vector<std::pair<std::string, std::string>> headers;
  bool keep_alive = true;  ///< HTTP/1.1 without "Connection: close", or 1.0 with keep-alive
  size_t body_length = 0;  ///< the body's bytes (read and dropped)

  /// The value of a header (name in lower case), or nullptr when absent.
  const std::string* header(std::string_view name) const;
};

/// @brief What parse_http_request found at the front of a buffer.
struct HttpParse {
  enum class State { incomplete, complete, error } state = State::incomplete;
  size_t consumed = 0;  ///< complete: the request's bytes (what follows is the next request)
  int status = 0;       ///< error: the status to answer with (then close the connection)
  std::string message;  ///< error: one line saying what is wrong
};

/// Parses the request at the front of `buffer` (leading empty lines are skipped). Incomplete
/// while more bytes may make it whole, an error as soon as a bound is crossed or the syntax is
/// wrong (400, 413, 414, 431, 501 for a Transfer-Encoding, 505 for another HTTP version).
/// Linear in the buffer's size; never throws except std::bad_alloc.
HttpParse parse_http_request(std::string_view buffer, const HttpLimits& limits, HttpRequest& out);

/// @brief A request target split and percent-decoded ('+' is a space in the query).
struct DecodedTarget {
  bool ok = false;        ///< false: a bad escape, or too many parameters (`error` says which)
  std::string error;      ///< when !ok
  std::string path;       ///< decoded; may hold any bytes (check valid_utf8)
  bool path_utf8 = true;  ///< the decoded path is valid UTF-8
  std::vector<std::pair<std::string, std::string>> params;  ///< in order, repeated keys kept
};
DecodedTarget decode_target(std::string_view target, size_t max_params);

/// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past
/// U+10FFFF).
bool valid_utf8(std::string_view s);

/// The reason phrase of a status ("OK", "Not Found", ...).
std::string_view reason_phrase(int status);

/// @brief A response: status, headers and a body that may be shared (an immutable body is made
/// once and sent to every client without a copy).
struct HttpResponse {
  int status = 200;
  std::vector<std::pair<std::string, std::string>> headers;  ///< besides Content-Length
  std::shared_ptr<const std::string> body;                   ///< may be null: no body
  bool send_body = true;    ///< false for HEAD: the head says the length, no body follows
  bool send_length = true;  ///< false: no Content-Length (HEAD of a search, never run)
  bool close = false;       ///< close the connection after this response

  std::string_view body_view() const { return body ? std::string_view(*body) : std::string_view(); }
  /// The status line and headers, ending in the empty line.
  std::string head() const;
};

/// Gzip (RFC 1952) of `data` at zlib level `level` (1 fastest .. 9 smallest).
std::string gzip_compress(std::string_view data, int level);

}  // namespace taut::viewer
