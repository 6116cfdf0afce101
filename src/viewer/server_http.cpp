// server_http.cpp: the viewer server's HTTP/1.1 layer: bounded request parsing, target decoding,
// response heads and gzip (server_http.hpp).
#include "server_http.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

namespace taut::viewer {

namespace {

bool is_tchar(unsigned char c) {
  if (c >= '0' && c <= '9') return true;
  if ((c | 0x20) >= 'a' && (c | 0x20) <= 'z') return true;
  return std::string_view("!#$%&'*+-.^_`|~").find(char(c)) != std::string_view::npos;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

HttpParse fail(int status, std::string message) {
  HttpParse p;
  p.state = HttpParse::State::error;
  p.status = status;
  p.message = std::move(message);
  return p;
}

// One comma-separated token list holds `token` (case-insensitive): "keep-alive, Upgrade".
bool list_has(std::string_view list, std::string_view token) {
  size_t begin = 0;
  while (begin <= list.size()) {
    const size_t comma = std::min(list.find(',', begin), list.size());
    if (lower(trim(list.substr(begin, comma - begin))) == token) return true;
    begin = comma + 1;
  }
  return false;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Percent-decodes `in`; false on a bad escape.
bool percent_decode(std::string_view in, bool plus_is_space, std::string& out) {
  out.clear();
  out.reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      const int hi = hex_value(in[i + 1]), lo = hex_value(in[i + 2]);
      if (hi < 0 || lo < 0) return false;
      out.push_back(char(hi * 16 + lo));
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  return true;
}

}  // namespace

const std::string* HttpRequest::header(std::string_view name) const {
  for (const auto& [k, v] : headers)
    if (k == name) return &v;
  return nullptr;
}

HttpParse parse_http_request(std::string_view buffer, const HttpLimits& limits, HttpRequest& out) {
  out = HttpRequest();
  size_t pos = 0;
  // Empty lines before a request are skipped (RFC 9112 2.2), within the request line's bound.
  while (pos < buffer.size() && (buffer[pos] == '\r' || buffer[pos] == '\n')) {
    ++pos;
    if (pos > limits.max_request_line) return fail(400, "malformed HTTP request");
  }
  const size_t start = pos;
  // The next line from `pos`: its text without CR LF, or nothing yet.
  const auto next_line = [&](size_t max, std::string_view& line, bool& too_long) {
    const size_t nl = buffer.find('\n', pos);
    const size_t end = nl == std::string_view::npos ? buffer.size() : nl;
    too_long = end - pos > max + 1;  // + 1: the CR
    if (nl == std::string_view::npos || too_long) return false;
    line = buffer.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    too_long = line.size() > max;
    pos = nl + 1;
    return !too_long;
  };

  std::string_view line;
  bool too_long = false;
  if (!next_line(limits.max_request_line, line, too_long)) {
    if (too_long)
      return fail(414, "request line too long (at most " + std::to_string(limits.max_request_line) +
                           " bytes)");
    return {};
  }
  // METHOD SP target SP HTTP/1.x
  const size_t sp1 = line.find(' ');
  const size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp1 == 0 || sp2 == std::string_view::npos ||
      line.find(' ', sp2 + 1) != std::string_view::npos)
    return fail(400, "malformed HTTP request line");
  const std::string_view method = line.substr(0, sp1), target = line.substr(sp1 + 1, sp2 - sp1 - 1),
                         version = line.substr(sp2 + 1);
  for (const char c : method)
    if (!is_tchar(static_cast<unsigned char>(c))) return fail(400, "malformed HTTP method");
  if (target.empty()) return fail(400, "malformed HTTP request target");
  for (const char c : target) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u >= 0x7f) return fail(400, "malformed HTTP request target");
  }
  if (version.size() != 8 || version.substr(0, 5) != "HTTP/" || version[6] != '.' ||
      version[5] < '0' || version[5] > '9' || version[7] < '0' || version[7] > '9')
    return fail(400, "malformed HTTP version");
  if (version[5] != '1') return fail(505, "only HTTP/1.0 and HTTP/1.1 are served");
  out.method = std::string(method);
  out.target = std::string(target);
  out.minor = version[7] - '0';

  size_t header_bytes = 0;
  bool has_length = false, has_host = false;
  std::string connection;
  while (true) {
    if (!next_line(limits.max_header_line, line, too_long)) {
      if (too_long)
        return fail(431, "header line too long (at most " + std::to_string(limits.max_header_line) +
                             " bytes)");
      if (buffer.size() - start > limits.max_request_line + limits.max_header_bytes + 2)
        return fail(431, "request headers too large");
      return {};
    }
    if (line.empty()) break;
    header_bytes += line.size() + 2;
    if (header_bytes > limits.max_header_bytes)
      return fail(431, "request headers too large (at most " +
                           std::to_string(limits.max_header_bytes) + " bytes)");
    if (out.headers.size() >= limits.max_headers)
      return fail(431,
                  "too many request headers (at most " + std::to_string(limits.max_headers) + ")");
    if (line.front() == ' ' || line.front() == '\t')
      return fail(400, "malformed header: folded lines are not accepted");
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0) return fail(400, "malformed header line");
    for (size_t i = 0; i < colon; ++i)
      if (!is_tchar(static_cast<unsigned char>(line[i]))) return fail(400, "malformed header name");
    const std::string_view value = trim(line.substr(colon + 1));
    for (const char c : value) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && u != '\t') || u == 0x7f) return fail(400, "malformed header value");
    }
    std::string name = lower(line.substr(0, colon));
    if (name == "content-length") {
      if (has_length) return fail(400, "Content-Length given twice");
      has_length = true;
      if (value.empty() || value.size() > 18 ||
          !std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return fail(400, "malformed Content-Length");
      out.body_length = std::stoull(std::string(value));
      if (out.body_length > limits.max_body)
        return fail(
            413, "request body too large (at most " + std::to_string(limits.max_body) + " bytes)");
    } else if (name == "transfer-encoding") {
      return fail(501, "Transfer-Encoding is not accepted (the API takes no body)");
    } else if (name == "host") {
      if (has_host) return fail(400, "Host given twice");
      has_host = true;
    } else if (name == "connection") {
      connection += std::string(value) + ",";
    }
    out.headers.emplace_back(std::move(name), std::string(value));
  }
  if (out.minor == 1 && !has_host) return fail(400, "an HTTP/1.1 request needs a Host header");
  out.keep_alive =
      out.minor == 1 ? !list_has(connection, "close") : list_has(connection, "keep-alive");
  if (buffer.size() - pos < out.body_length) return {};
  HttpParse p;
  p.state = HttpParse::State::complete;
  p.consumed = pos + out.body_length;
  return p;
}

DecodedTarget decode_target(std::string_view target, size_t max_params) {
  DecodedTarget d;
  const size_t q = target.find('?');
  const std::string_view raw_path = target.substr(0, q);
  if (raw_path.empty() || raw_path.front() != '/') {
    d.error = "the request target must be a path starting with '/'";
    return d;
  }
  if (!percent_decode(raw_path, false, d.path)) {
    d.error = "bad percent escape in the request path";
    return d;
  }
  d.path_utf8 = valid_utf8(d.path);
  if (q != std::string_view::npos) {
    std::string_view query = target.substr(q + 1);
    const size_t hash = query.find('#');
    if (hash != std::string_view::npos) query = query.substr(0, hash);
    size_t begin = 0;
    while (begin < query.size()) {
      const size_t amp = std::min(query.find('&', begin), query.size());
      const std::string_view part = query.substr(begin, amp - begin);
      begin = amp + 1;
      if (part.empty()) continue;
      if (d.params.size() >= max_params) {
        d.error = "too many query parameters (at most " + std::to_string(max_params) + ")";
        return d;
      }
      const size_t eq = part.find('=');
      std::string key, value;
      if (!percent_decode(part.substr(0, eq), true, key) ||
          (eq != std::string_view::npos && !percent_decode(part.substr(eq + 1), true, value))) {
        d.error = "bad percent escape in the query";
        return d;
      }
      if (!valid_utf8(key) || !valid_utf8(value)) {
        d.error = "a query parameter is not valid UTF-8";
        return d;
      }
      d.params.emplace_back(std::move(key), std::move(value));
    }
  }
  d.ok = true;
  return d;
}

bool valid_utf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t n = 0;
    uint32_t cp = 0, min = 0;
    if ((c & 0xe0) == 0xc0) {
      n = 1, cp = c & 0x1f, min = 0x80;
    } else if ((c & 0xf0) == 0xe0) {
      n = 2, cp = c & 0x0f, min = 0x800;
    } else if ((c & 0xf8) == 0xf0) {
      n = 3, cp = c & 0x07, min = 0x10000;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;
    for (size_t k = 1; k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3f);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += n + 1;
  }
  return true;
}

std::string_view reason_phrase(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    case 505:
      return "HTTP Version Not Supported";
    default:
      return "Unknown";
  }
}

std::string HttpResponse::head() const {
  std::string h =
      "HTTP/1.1 " + std::to_string(status) + " " + std::string(reason_phrase(status)) + "\r\n";
  for (const auto& [k, v] : headers) h += k + ": " + v + "\r\n";
  if (send_length) h += "Content-Length: " + std::to_string(body_view().size()) + "\r\n";
  h += close ? "Connection: close\r\n" : "Connection: keep-alive\r\n";
  h += "\r\n";
  return h;
}

std::string gzip_compress(std::string_view data, int level) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("gzip: deflateInit2 failed");
  std::string out;
  out.resize(deflateBound(&z, uLong(std::min<size_t>(data.size(), 1u << 30))) + 64);
  size_t in_pos = 0;
  int rc = Z_OK;
  do {
    const size_t chunk = std::min<size_t>(data.size() - in_pos, 1u << 30);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data() + in_pos));
    z.avail_in = uInt(chunk);
    in_pos += chunk;
    const int flush = in_pos == data.size() ? Z_FINISH : Z_NO_FLUSH;
    do {
      if (z.total_out + 65536 > out.size()) out.resize(out.size() * 2 + 65536);
      z.next_out = reinterpret_cast<Bytef*>(out.data() + z.total_out);
      z.avail_out = uInt(std::min<size_t>(out.size() - z.total_out, 1u << 30));
      rc = deflate(&z, flush);
    } while (z.avail_out == 0 || (flush == Z_FINISH && rc == Z_OK));
  } while (in_pos < data.size());
  const size_t n = z.total_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip: deflate failed");
  out.resize(n);
  return out;
}

}  // namespace taut::viewer
