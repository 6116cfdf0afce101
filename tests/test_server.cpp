// test_server.cpp: the viewer's HTTP API through a real client: good, bad and concurrent requests.
#include <gtest/gtest.h>
#include <httplib.h>

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "reference.hpp"
#include "taut/io/json.hpp"
#include "taut/io/map_loader.hpp"
#include "taut/io/movingai.hpp"
#include "taut/search.hpp"
#include "taut/trajectory.hpp"
#include "viewer/server.hpp"
#include "viewer/server_http.hpp"

namespace taut {
namespace {

using io::Json;

// A server on an ephemeral loopback port, serving from a thread until the fixture ends.
class Running {
 public:
  Running(std::shared_ptr<const TangentGraph> graph, std::string name,
          viewer::ServeLimits limits = {})
      : server_(std::move(graph), {std::move(name), std::nullopt, 12.5}, limits) {
    port_ = server_.bind("127.0.0.1", 0);
    thread_ = std::thread([this] { server_.listen(); });
  }
  ~Running() {
    server_.stop();
    thread_.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(120, 0);
    return c;
  }
  viewer::ViewerServer& server() { return server_; }
  int port() const { return port_; }

 private:
  viewer::ViewerServer server_;
  int port_ = 0;
  std::thread thread_;
};

std::shared_ptr<const TangentGraph> graph_of(const std::vector<std::string>& rows) {
  return std::make_shared<const TangentGraph>(TangentGraph::build(test::grid_from_rows(rows)));
}

std::shared_ptr<const TangentGraph> berlin() {
  static const auto g = std::make_shared<const TangentGraph>(
      TangentGraph::build(io::read_movingai_map(TAUT_DATA_DIR "/maps/Berlin_1_256.map")));
  return g;
}

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A raw client socket to 127.0.0.1:port (loopback only), for what httplib's client will not send.
class Raw {
 public:
  explicit Raw(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = fd_ >= 0 && ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Raw() { close(); }
  Raw(const Raw&) = delete;
  Raw& operator=(const Raw&) = delete;
  bool ok() const { return ok_; }
  // False when the server closed or reset the connection.
  bool send(std::string_view data) {
    while (!data.empty()) {
      const ssize_t n = ::send(fd_, data.data(), data.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      data.remove_prefix(size_t(n));
    }
    return true;
  }
  // Reads until the server closes or `ms` pass; the bytes so far.
  std::string read_all(int ms) {
    return read_until(ms, [](const std::string&) { return false; });
  }
  // Reads until `count` answers (counted by their status lines) arrived, or `ms` pass.
  std::string read_answers(size_t count, int ms) {
    return read_until(ms, [count](const std::string& out) { return answers(out) >= count; });
  }
  // Reads until done(bytes so far), the server closes, or `ms` pass; the bytes so far.
  template <class Done>
  std::string read_until(int ms, Done done) {
    std::string out;
    const auto end = Clock::now() + std::chrono::milliseconds(ms);
    while (Clock::now() < end && !done(out)) {
      pollfd p{fd_, POLLIN, 0};
      const int left = int(std::max<long long>(
          1, std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count()));
      if (::poll(&p, 1, left) <= 0) break;
      char buf[65536];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buf, size_t(n));
    }
    return out;
  }
  static size_t answers(const std::string& s) {
    size_t n = 0;
    for (size_t p = s.find("HTTP/1.1 "); p != std::string::npos; p = s.find("HTTP/1.1 ", p + 1))
      ++n;
    return n;
  }
  bool closed() const { return closed_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  // Closes with a reset (RST) instead of a FIN, as a client killed or aborting mid-way may.
  void reset() {
    if (fd_ < 0) return;
    const linger l{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    close();
  }

 private:
  int fd_ = -1;
  bool ok_ = false, closed_ = false;
};

int status_of(const std::string& answer) {
  return answer.rfind("HTTP/1.1 ", 0) == 0 ? std::atoi(answer.c_str() + 9) : -1;
}

// A 40x40 map of pillars; the slow query walls its goal in with avoid rectangles, so no path
// reaches it and the search explores until its budget ends, the server stops or it is cut.
std::shared_ptr<const TangentGraph> pillars() {
  static const auto g = [] {
    std::vector<std::string> rows;
    for (int y = 0; y < 40; ++y) {
      std::string row;
      for (int x = 0; x < 40; ++x) row += x % 4 == 2 && y % 4 == 2 ? '@' : '.';
      rows.push_back(row);
    }
    return graph_of(rows);
  }();
  return g;
}
const char* const kSlowQuery =
    "/api/paths?start=0,0&goal=20,20&k=5&avoid=19,19,21,19&avoid=19,21,21,21"
    "&avoid=19,20,19,20&avoid=21,20,21,20";
const char* const kCheapQuery = "/api/paths?start=0,0&goal=3,0&k=1";

std::string get_request(const std::string& target, const std::string& extra = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra + "\r\n";
}

template <class Pred>
bool wait_for(Pred pred, int ms) {
  const auto end = Clock::now() + std::chrono::milliseconds(ms);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

Json get_json(httplib::Client& c, const std::string& target, int expected_status) {
  const auto res = c.Get(target.c_str());
  EXPECT_TRUE(res) << target << ": no response";
  if (!res) return Json();
  EXPECT_EQ(res->status, expected_status) << target << ": " << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << target;
  return Json::parse(res->body);
}

// The error message of a request that must be refused with 400.
std::string bad(httplib::Client& c, const std::string& target) {
  const Json j = get_json(c, target, 400);
  EXPECT_TRUE(j.is_object() && j.contains("error") && j["error"].is_string()) << target;
  return j.value("error", std::string());
}

TEST(Server, AnswersWithTheJsonOfTautPaths) {
  Running run(graph_of({"...", ".@.", "..."}), "tiny.map");
  auto c = run.client();
  const auto res = c.Get("/api/paths?start=0,1&goal=2,1&k=10");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  const Json j = Json::parse(res->body);
  EXPECT_EQ(j["map"]["file"], "tiny.map");
  EXPECT_EQ(j["map"]["width"], 3);
  EXPECT_EQ(j["start"], Json::array({0, 1}));
  EXPECT_EQ(j["goal"], Json::array({2, 1}));
  EXPECT_EQ(j["k"], 10);
  EXPECT_EQ(j["search"], "best");
  EXPECT_EQ(j["status"], "exhausted");
  EXPECT_EQ(j["reachable"], true);
  ASSERT_EQ(j["paths"].size(), 2u);
  for (const Json& p : j["paths"]) {
    EXPECT_NEAR(p["length"].get<double>(), 1 + std::sqrt(2.0), 1e-12);
    EXPECT_EQ(p["waypoints"].size(), 4u);
    EXPECT_EQ(p["waypoints"][0], Json::array({0.5, 1.5}));
  }
  EXPECT_EQ(j["graph"]["nodes"], 4);
  EXPECT_EQ(j["timing_ms"]["graph"], 12.5);

  // Byte for byte what `taut paths --json` writes for the same query, timings aside.
  io::AnswerInfo a;
  a.map_file = "tiny.map";
  a.width = a.height = 3;
  a.start = {0, 1};
  a.goal = {2, 1};
  a.k = 10;
  a.result = find_paths(*graph_of({"...", ".@.", "..."}), a.start, a.goal, {});
  const HomotopyWords words(test::grid_from_rows({"...", ".@.", "..."}));
  a.words = &words;
  a.graph_nodes = 4;
  a.graph_edges = j["graph"]["edges"].get<size_t>();
  a.include_timing = false;
  Json served = j;
  served.erase("timing_ms");
  served.erase("stats");
  EXPECT_EQ(io::format_json(served) + "\n", io::format_json(io::answer_to_json(a)) + "\n");
  // And the text is that formatter's (one key per line, a path per line), ending in a newline.
  EXPECT_EQ(res->body, io::format_json(j) + "\n");
}

TEST(Server, ARosMapAnswersInTheWorldFrameToo) {
  const io::LoadedMap map = io::load_map(TAUT_TEST_MAPS "/ros/office.yaml");
  ASSERT_TRUE(map.frame);
  auto graph = std::make_shared<const TangentGraph>(TangentGraph::build(map.grid));
  Running run(graph, "office.yaml");
  viewer::ViewerServer framed(graph, {"office.yaml", map.frame, 12.5});
  const int port = framed.bind("127.0.0.1", 0);
  std::thread serving([&] { framed.listen(); });
  httplib::Client c("127.0.0.1", port);
  Cell start{-1, -1}, goal{-1, -1};
  for (int y = 0; y < map.grid.height() && goal.x < 0; ++y)
    for (int x = 0; x < map.grid.width(); ++x)
      if (!map.grid.blocked(x, y) && graph->regions().label({x, y}) >= 0) {
        if (start.x < 0)
          start = {x, y};
        else if (graph->regions().label({x, y}) == graph->regions().label(start) &&
                 std::abs(x - start.x) + std::abs(y - start.y) > 20)
          goal = {x, y};
      }
  ASSERT_GE(goal.x, 0);
  const std::string query = "/api/paths?k=4&start=" + std::to_string(start.x) + "," +
                            std::to_string(start.y) + "&goal=" + std::to_string(goal.x) + "," +
                            std::to_string(goal.y);
  const Json j = get_json(c, query, 200);
  EXPECT_EQ(j["frame"]["resolution"], 0.1);
  ASSERT_FALSE(j["paths"].empty());
  EXPECT_TRUE(j["paths"][0].contains("waypoints_world"));
  // The same as `taut paths --json` builds it.
  io::AnswerInfo a;
  a.map_file = "office.yaml";
  a.width = map.grid.width();
  a.height = map.grid.height();
  a.start = start;
  a.goal = goal;
  a.k = 4;
  QueryOptions o;
  o.k = 4;
  a.result = find_paths(*graph, start, goal, o);
  const HomotopyWords words(map.grid);
  a.words = &words;
  a.graph_nodes = graph->node_count();
  a.graph_edges = graph->edge_count();
  a.include_timing = false;
  a.frame = map.frame;
  Json served = j;
  served.erase("timing_ms");
  served.erase("stats");
  EXPECT_EQ(io::format_json(served), io::format_json(io::answer_to_json(a)));
  // /api/map tells the page the frame; the unframed server says nothing of one.
  EXPECT_EQ(get_json(c, "/api/map", 200)["frame"]["origin"], Json::array({-2.0, 1.0, 0.0}));
  auto plain = run.client();
  EXPECT_FALSE(get_json(plain, "/api/map", 200).contains("frame"));
  EXPECT_FALSE(get_json(plain, query, 200).contains("frame"));
  framed.stop();
  serving.join();
}

TEST(Server, KPathsInNonDecreasingLengthOnARealMap) {
  Running run(berlin(), "Berlin_1_256.map");
  auto c = run.client();
  for (const std::string search : {"best", "paper"}) {
    const Json j = get_json(c, "/api/paths?start=59,72&goal=109,214&k=25&search=" + search, 200);
    EXPECT_EQ(j["search"], search);
    EXPECT_EQ(j["status"], "k_reached");
    ASSERT_EQ(j["paths"].size(), 25u);
    for (size_t i = 0; i < 25; ++i) {
      EXPECT_EQ(j["paths"][i]["rank"], i);
      if (i > 0) {
        EXPECT_LE(j["paths"][i - 1]["length"].get<double>(), j["paths"][i]["length"].get<double>());
      }
    }
  }
  // Same answer as the library gives directly.
  const QueryResult direct = find_paths(*berlin(), {59, 72}, {109, 214}, {});
  const Json j = get_json(c, "/api/paths?start=59,72&goal=109,214", 200);
  ASSERT_EQ(j["paths"].size(), direct.paths.size());
  for (size_t i = 0; i < direct.paths.size(); ++i)
    EXPECT_EQ(j["paths"][i]["length"].get<double>(), direct.paths[i].length);
}

TEST(Server, ConstraintsReachTheSearch) {
  Running run(berlin(), "Berlin_1_256.map");
  auto c = run.client();
  const Json all = get_json(c, "/api/paths?start=59,72&goal=109,214&k=50", 200);
  const double best = all["paths"][0]["length"].get<double>();
  const Json near =
      get_json(c, "/api/paths?start=59,72&goal=109,214&k=50&max_length_ratio=1.02", 200);
  ASSERT_FALSE(near["paths"].empty());
  EXPECT_LT(near["paths"].size(), all["paths"].size());
  for (const Json& p : near["paths"]) EXPECT_LE(p["length"].get<double>(), best * 1.02 + 1e-9);

  // Avoiding a box around the shortest path's first bend changes the first answer.
  const Json& bend = all["paths"][0]["waypoints"][1];
  const int bx = int(bend[0].get<double>()), by = int(bend[1].get<double>());
  const std::string box = std::to_string(bx - 1) + "," + std::to_string(by - 1) + "," +
                          std::to_string(bx) + "," + std::to_string(by);
  const Json avoided = get_json(c, "/api/paths?start=59,72&goal=109,214&k=3&avoid=" + box, 200);
  ASSERT_FALSE(avoided["paths"].empty());

  // Every obstacle small: one group, its shortest path the shortest path; the answer's "class".
  const Json merged =
      get_json(c, "/api/paths?start=59,72&goal=109,214&k=1&min_obstacle=1000000000", 200);
  ASSERT_EQ(merged["paths"].size(), 1u);
  EXPECT_EQ(merged["paths"][0]["waypoints"], all["paths"][0]["waypoints"]);
  EXPECT_EQ(merged["paths"][0]["class"], all["paths"][0]["class"]);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&min_obstacle=-1").find("min_obstacle"),
            std::string::npos);
  EXPECT_GT(avoided["paths"][0]["length"].get<double>(), best);

  QueryOptions turn;
  turn.constraints.max_turn_deg = 30;
  const QueryResult direct = find_paths(*berlin(), {59, 72}, {109, 214}, turn);
  const Json turned = get_json(c, "/api/paths?start=59,72&goal=109,214&max_turn=30", 200);
  ASSERT_EQ(turned["paths"].size(), direct.paths.size());
  for (size_t i = 0; i < direct.paths.size(); ++i)
    EXPECT_EQ(turned["paths"][i]["length"].get<double>(), direct.paths[i].length);
}

// smooth=1: the answer of taut paths --smooth, a trajectory per path, the same as the library's.
TEST(Server, TrajectoriesOnRequest) {
  Running run(berlin(), "Berlin_1_256.map");
  auto c = run.client();
  const Json j = get_json(
      c, "/api/paths?start=59,72&goal=109,214&k=5&smooth=1&clearance=0.25&min_turn_radius=1", 200);
  QueryOptions q;
  q.k = 5;
  const QueryResult direct = find_paths(*berlin(), {59, 72}, {109, 214}, q);
  TrajectoryOptions o;
  o.clearance = 0.25;
  o.min_turn_radius = 1;
  const std::vector<Trajectory> ts = TrajectoryPlanner(berlin()->grid()).plan_all(direct.paths, o);
  ASSERT_EQ(j["paths"].size(), ts.size());
  for (size_t i = 0; i < ts.size(); ++i) {
    const Json& t = j["paths"][i]["trajectory"];
    EXPECT_EQ(t["status"], ts[i].feasible() ? "ok" : "infeasible");
    EXPECT_NEAR(t["length"].get<double>(), ts[i].length, 1e-9);
    EXPECT_EQ(t["points"].size(), ts[i].samples.size());
  }
  EXPECT_FALSE(get_json(c, "/api/paths?start=59,72&goal=109,214&k=1", 200)["paths"][0].contains(
      "trajectory"));
  EXPECT_NE(bad(c, "/api/paths?start=59,72&goal=109,214&clearance=1").find("needs smooth=1"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=59,72&goal=109,214&smooth=1&clearance=-1").find("clearance"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=59,72&goal=109,214&smooth=2").find("smooth must be 0 or 1"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=59,72&goal=109,214&smooth=1&sample_spacing=0.01")
                .find("at least 0.05"),
            std::string::npos);
  EXPECT_NE(
      bad(c, "/api/paths?start=59,72&goal=109,214&smooth=1&min_turn_radius=65").find("at most 64"),
      std::string::npos);
  // 1000 curves of about 160 cells at 0.05: more than a million samples.
  EXPECT_NE(bad(c, "/api/paths?start=59,72&goal=109,214&k=1000&smooth=1&sample_spacing=0.05")
                .find("raise sample_spacing or lower k"),
            std::string::npos);
}

TEST(Server, UnreachableGoalIsANormalAnswer) {
  Running run(graph_of({"..@..", "..@..", "..@.."}), "wall.map");
  auto c = run.client();
  const Json j = get_json(c, "/api/paths?start=0,0&goal=4,2&k=3", 200);
  EXPECT_EQ(j["reachable"], false);
  EXPECT_EQ(j["status"], "exhausted");
  EXPECT_TRUE(j["paths"].empty());
}

TEST(Server, BadRequestsGet400WithAMessage) {
  Running run(graph_of({"...", ".@.", "..."}), "tiny.map");
  auto c = run.client();
  EXPECT_NE(bad(c, "/api/paths?goal=2,1").find("start=X,Y is required"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1").find("goal=X,Y is required"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0;1&goal=2,1").find("expected X,Y"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1,2&goal=2,1").find("expected X,Y"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=-1,1&goal=2,1").find("expected X,Y"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=3,1").find("goal 3,1 is outside the 3x3 map"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=1,1&goal=2,1").find("start 1,1 is a blocked cell"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&k=0").find("k must be at least 1, found 0"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&k=1001").find("k must be at most 1000"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&k=ten").find("expected a whole number"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&k=2.5").find("expected a whole number"),
            std::string::npos);
  EXPECT_NE(
      bad(c, "/api/paths?start=0,1&goal=2,1&search=dfs").find("search must be 'best' or 'paper'"),
      std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&K=3").find("unknown parameter 'K'"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&k=3&k=4").find("'k' given twice"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&time_limit=0").find("time_limit"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&time_limit=5001").find("at most 5000 ms"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&time_limit=nan").find("expected a number"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&max_length_ratio=0.5").find("at least 1"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&max_turn=181").find("(0, 180]"),
            std::string::npos);
  // As on the command line and in Python: a constraint given is on; leaving it out turns it off.
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&max_turn=0").find("(0, 180]"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&max_length_ratio=0").find("at least 1"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&avoid=1,1,0,0").find("X0 must not exceed X1"),
            std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=0,1&goal=2,1&avoid=1,1,2").find("X0,Y0,X1,Y1"),
            std::string::npos);
  std::string many = "/api/paths?start=0,1&goal=2,1";
  for (int i = 0; i < 65; ++i) many += "&avoid=0,0," + std::to_string(i) + ",0";
  EXPECT_NE(bad(c, many).find("at most 64 avoid rectangles"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths.svg?start=9,9&goal=2,1").find("outside"), std::string::npos);
  EXPECT_NE(bad(c, "/api/map?x=1").find("takes no parameters"), std::string::npos);
}

TEST(Server, MapGraphSvgAndAssets) {
  Running run(graph_of({"....", ".@..", "...@"}), "small.map");
  auto c = run.client();
  const Json map = get_json(c, "/api/map", 200);
  EXPECT_EQ(map["width"], 4);
  EXPECT_EQ(map["height"], 3);
  EXPECT_EQ(map["rows"], Json::array({"....", ".@..", "...@"}));
  EXPECT_EQ(map["limits"]["max_k"], 1000);
  const Json graph = get_json(c, "/api/graph", 200);
  EXPECT_EQ(graph["edges"], map["graph"]["edges"]);
  EXPECT_EQ(graph["listed"], graph["edges"]);
  EXPECT_EQ(graph["segments"].size(), graph["edges"].get<size_t>());
  for (const Json& s : graph["segments"]) EXPECT_EQ(s.size(), 4u);

  const auto svg = c.Get("/api/paths.svg?start=0,0&goal=3,1&k=3");
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->status, 200);
  EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_NE(svg->get_header_value("Content-Disposition").find("taut-paths.svg"), std::string::npos);
  EXPECT_NE(svg->body.find("<svg"), std::string::npos);

  for (const auto& [path, type] :
       {std::pair{"/", "text/html"}, std::pair{"/app.js", "text/javascript"},
        std::pair{"/style.css", "text/css"}}) {
    const auto res = c.Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 200) << path;
    EXPECT_EQ(res->get_header_value("Content-Type").rfind(type, 0), 0u) << path;
    EXPECT_EQ(res->body, std::string(viewer::embedded_assets().at(path).content)) << path;
    EXPECT_FALSE(res->body.empty());
  }
  // Nothing but the embedded assets: no file from a request's path.
  for (const char* path :
       {"/../CMakeLists.txt", "/web/app.js", "/etc/passwd", "/%2e%2e/x", "/api"}) {
    const Json j = get_json(c, path, 404);
    EXPECT_TRUE(j.contains("error")) << path;
  }
}

TEST(Server, EditsUpdateTheGraphAndTheAnswers) {
  // The 7x5 block map: two classes around the obstacle; a wall at column 5 cuts the goal off.
  const std::vector<std::string> rows = {".......", ".......", "..@@...", ".......", "......."};
  Running run(graph_of(rows), "block.map");
  auto c = run.client();
  const Json before = get_json(c, "/api/paths?start=0,2&goal=6,2&k=5", 200);
  EXPECT_EQ(before["paths"].size(), 2u);
  const Json u = get_json(c, "/api/update?block=5,0;5,1;5,2;5,3&block=5,4", 200);
  EXPECT_EQ(u["version"], 1);
  EXPECT_EQ(u["changed"], 5);
  EXPECT_GE(u["update_ms"].get<double>(), 0.0);
  std::vector<std::string> walled = rows;
  for (auto& r : walled) r[5] = '@';
  const auto fresh = TangentGraph::build(test::grid_from_rows(walled));
  EXPECT_EQ(u["nodes"], fresh.node_count());
  EXPECT_EQ(u["edges"], fresh.edge_count());
  const Json map = get_json(c, "/api/map", 200);
  EXPECT_EQ(map["rows"], Json(walled));
  EXPECT_EQ(map["graph"]["edges"], fresh.edge_count());
  EXPECT_EQ(get_json(c, "/api/graph", 200)["edges"], fresh.edge_count());
  const Json cut = get_json(c, "/api/paths?start=0,2&goal=6,2&k=5", 200);
  EXPECT_EQ(cut["reachable"], false);
  EXPECT_EQ(cut["graph"]["edges"], fresh.edge_count());
  // A blocked end is refused; freeing one wall cell opens one way round again.
  EXPECT_TRUE(get_json(c, "/api/paths?start=5,2&goal=6,2", 400).contains("error"));
  const Json f = get_json(c, "/api/update?free=5,4", 200);
  EXPECT_EQ(f["version"], 2);
  const Json open = get_json(c, "/api/paths?start=0,2&goal=6,2&k=5", 200);
  EXPECT_EQ(open["reachable"], true);
  std::vector<std::string> gap = walled;
  gap[4][5] = '.';
  const auto answer =
      find_paths(TangentGraph::build(test::grid_from_rows(gap)), {0, 2}, {6, 2}, QueryOptions{});
  ASSERT_EQ(open["paths"].size(), answer.paths.size());
  for (size_t i = 0; i < answer.paths.size(); ++i)
    EXPECT_EQ(open["paths"][i]["length"].get<double>(), answer.paths[i].length);
  // Bad edits: 400 and nothing changes.
  for (const char* bad : {"/api/update?block=7,0", "/api/update?block=1", "/api/update?paint=1,1",
                          "/api/update?block=1,1&free=1,1", "/api/update?free=-1,0"}) {
    const Json j = get_json(c, bad, 400);
    EXPECT_TRUE(j.contains("error")) << bad;
  }
  EXPECT_EQ(get_json(c, "/api/update?free=0,0", 200)["version"], 3);  // no change, a version
  EXPECT_EQ(get_json(c, "/api/map", 200)["rows"], Json(gap));
}

TEST(Server, EditsCanBeTurnedOff) {
  viewer::ServeLimits limits;
  limits.max_edit_cells = 0;
  Running run(graph_of({"...", ".@.", "..."}), "tiny.map", limits);
  auto c = run.client();
  EXPECT_EQ(get_json(c, "/api/update?block=0,0", 400)["error"],
            "/api/update changes at most 0 cells at once");
}

TEST(Server, GraphListIsCapped) {
  viewer::ServeLimits limits;
  limits.max_graph_edges = 100;
  Running run(berlin(), "Berlin_1_256.map", limits);
  auto c = run.client();
  const Json graph = get_json(c, "/api/graph", 200);
  EXPECT_EQ(graph["edges"], berlin()->edge_count());
  EXPECT_LE(graph["listed"].get<size_t>(), 100u);
  EXPECT_GE(graph["listed"].get<size_t>(), 50u);  // an even sample, not a handful
  EXPECT_EQ(graph["segments"].size(), graph["listed"].get<size_t>());
}

TEST(Server, RefusesOtherMethodsForeignHostsAndHugeRequests) {
  Running run(graph_of({"...", ".@.", "..."}), "tiny.map");
  auto c = run.client();
  const auto post = c.Post("/api/paths", "x", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  const auto big = c.Post("/api/paths", std::string(100'000, 'x'), "text/plain");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  const auto foreign = c.Get("/api/map", {{"Host", "attacker.example:80"}});
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  EXPECT_NE(foreign->body.find("localhost"), std::string::npos);
  const auto local = c.Get("/api/map", {{"Host", "localhost:8080"}});
  ASSERT_TRUE(local);
  EXPECT_EQ(local->status, 200);
  const auto long_uri = c.Get(("/api/paths?start=" + std::string(9000, '1')).c_str());
  ASSERT_TRUE(long_uri);
  EXPECT_EQ(long_uri->status, 414);
}

TEST(Server, ConcurrentRequestsFromSeveralThreads) {
  Running run(berlin(), "Berlin_1_256.map");
  const std::vector<std::pair<Cell, Cell>> queries = {{{59, 72}, {109, 214}},
                                                      {{10, 10}, {240, 240}},
                                                      {{200, 30}, {30, 200}},
                                                      {{128, 5}, {128, 250}}};
  std::vector<QueryResult> expected;
  std::vector<std::pair<Cell, Cell>> usable;
  for (const auto& [s, g] : queries) {
    if (berlin()->grid().blocked(s) || berlin()->grid().blocked(g)) continue;
    QueryOptions o;
    o.k = 8;
    expected.push_back(find_paths(*berlin(), s, g, o));
    usable.push_back({s, g});
  }
  ASSERT_GE(usable.size(), 2u);
  std::atomic<int> ok{0}, wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      auto c = run.client();
      for (int i = 0; i < 8; ++i) {
        const size_t q = size_t(t + i) % usable.size();
        const auto& [s, g] = usable[q];
        const auto res =
            c.Get(("/api/paths?k=8&start=" + std::to_string(s.x) + "," + std::to_string(s.y) +
                   "&goal=" + std::to_string(g.x) + "," + std::to_string(g.y))
                      .c_str());
        bool same = res && res->status == 200;
        if (same) {
          const Json j = Json::parse(res->body);
          same = j["paths"].size() == expected[q].paths.size();
          for (size_t r = 0; same && r < expected[q].paths.size(); ++r)
            same = j["paths"][r]["length"].get<double>() == expected[q].paths[r].length;
        }
        (same ? ok : wrong)++;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok, 32);
  EXPECT_EQ(wrong, 0);
}

TEST(Server, ASlowRequestDoesNotBlockOthersAndStopCancelsIt) {
  // The goal is walled in by avoid rectangles: no path can reach it, so the search explores the
  // many partial paths among the pillars until its budget ends or the server stops.
  std::vector<std::string> rows;
  for (int y = 0; y < 40; ++y) {
    std::string row;
    for (int x = 0; x < 40; ++x) row += x % 4 == 2 && y % 4 == 2 ? '@' : '.';
    rows.push_back(row);
  }
  viewer::ServeLimits limits;
  limits.max_time_limit_ms = 600'000;
  auto run = std::make_unique<Running>(graph_of(rows), "pillars.map", limits);
  std::atomic<bool> slow_done{false};
  int slow_status = 0;
  std::thread slow([&] {
    auto c = run->client();
    const auto res = c.Get(
        "/api/paths?start=0,0&goal=20,20&k=5&avoid=19,19,21,19&avoid=19,21,21,21"
        "&avoid=19,20,19,20&avoid=21,20,21,20");
    slow_status = res ? res->status : -1;
    slow_done = true;
  });
  // Wait until the slow search runs (a worker holds it), so the fast ones truly overlap it.
  for (int i = 0; i < 20000 && run->server().stats().running == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(run->server().stats().running, 1u) << "the slow search never started";
  std::vector<std::thread> fast;
  std::atomic<int> fast_ok{0};
  for (int t = 0; t < 3; ++t)
    fast.emplace_back([&] {
      auto c = run->client();
      for (int i = 0; i < 5; ++i) {
        const auto res = c.Get("/api/paths?start=0,0&goal=39,39&k=5");
        if (res && res->status == 200 && Json::parse(res->body)["paths"].size() == 5) ++fast_ok;
      }
    });
  for (auto& th : fast) th.join();
  EXPECT_EQ(fast_ok, 15);
  EXPECT_FALSE(slow_done) << "the slow search (budget 10 minutes) ended early";
  run->server().stop();  // cancels the slow search
  slow.join();
  EXPECT_TRUE(slow_status == 503 || slow_status == -1) << slow_status;
  run.reset();
}

TEST(Server, ABusyPortIsAnError) {
  Running run(graph_of({"..."}), "line.map");
  viewer::ViewerServer second(graph_of({"..."}), {"line.map", std::nullopt, 0});
  EXPECT_THROW(second.bind("127.0.0.1", run.port()), std::runtime_error);
}

TEST(Server, LoopbackHosts) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "localhost", "LocalHost", "::1", "[::1]"})
    EXPECT_TRUE(viewer::is_loopback_host(h)) << h;
  for (const char* h : {"0.0.0.0", "::", "192.168.1.2", "example.com", "128.0.0.1", ""})
    EXPECT_FALSE(viewer::is_loopback_host(h)) << h;
}

// ---- hostile clients (all on loopback, every loop bounded in count and time) ----

TEST(Server, SlowlorisIsCutByTheWholeRequestDeadline) {
  viewer::ServeLimits limits;
  limits.request_timeout_ms = 800;
  Running run(graph_of({"....", "....", "...."}), "tiny.map", limits);
  // 8 connections (as many as workers) each send one header line every 150 ms: each line
  // arrives well within any per-read timeout, but the whole request never does.
  std::vector<std::unique_ptr<Raw>> loris;
  for (int i = 0; i < 8; ++i) {
    loris.push_back(std::make_unique<Raw>(run.port()));
    ASSERT_TRUE(loris.back()->ok());
    loris.back()->send("GET /api/map HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  }
  const auto t0 = Clock::now();
  std::vector<bool> cut(loris.size(), false);
  int cheap_ok = 0;
  for (int round = 0; round < 20 && std::count(cut.begin(), cut.end(), true) < 8; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    for (size_t i = 0; i < loris.size(); ++i)
      if (!cut[i] && !loris[i]->send("X-Slow-" + std::to_string(round) + ": a\r\n")) cut[i] = true;
    auto c = run.client();  // meanwhile another client is answered
    const auto res = c.Get("/api/map");
    if (res && res->status == 200) ++cheap_ok;
    for (size_t i = 0; i < loris.size(); ++i) {
      if (cut[i]) continue;
      const std::string got = loris[i]->read_all(1);
      if (!got.empty()) {
        EXPECT_EQ(status_of(got), 408) << got;
        cut[i] = true;
      }
      if (loris[i]->closed()) cut[i] = true;
    }
  }
  const double elapsed = ms_since(t0);
  EXPECT_EQ(std::count(cut.begin(), cut.end(), true), 8);
  EXPECT_LT(elapsed, 2500) << "the request deadline is 800 ms";
  EXPECT_GE(cheap_ok, 3);
  std::printf("slowloris: 8 connections cut after %.0f ms (deadline 800 ms)\n", elapsed);
}

TEST(Server, StopsWithinASecondCancellingSearchesAndSlowClients) {
  viewer::ServeLimits limits;
  limits.max_time_limit_ms = 600'000;
  auto server = std::make_unique<viewer::ViewerServer>(
      pillars(), viewer::ServedMap{"pillars.map", std::nullopt, 0}, limits);
  const int port = server->bind("127.0.0.1", 0);
  std::thread serving([&] { server->listen(); });
  std::vector<std::unique_ptr<Raw>> clients;
  for (int i = 0; i < 8; ++i) {  // slowloris connections, half a request each
    clients.push_back(std::make_unique<Raw>(port));
    clients.back()->send("GET /api/map HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  }
  for (int i = 0; i < 4; ++i) {  // searches that would run for 10 minutes
    clients.push_back(std::make_unique<Raw>(port));
    clients.back()->send(get_request(kSlowQuery));
  }
  ASSERT_TRUE(wait_for([&] { return server->stats().running == 4; }, 3000));
  const auto t0 = Clock::now();
  server->stop();
  serving.join();
  const double stop_ms = ms_since(t0);
  EXPECT_LT(stop_ms, 1000);
  // The searches' clients were told why.
  for (size_t i = 8; i < clients.size(); ++i) {
    const std::string got = clients[i]->read_all(500);
    EXPECT_TRUE(got.empty() || status_of(got) == 503) << got;
  }
  std::printf("stop(): returned after %.1f ms with 4 searches and 8 slow clients\n", stop_ms);
  server.reset();
}

TEST(Server, HeaderFloodIsCutAtTheCaps) {
  Running run(graph_of({"...", "...", "..."}), "tiny.map");
  {  // Endless short header lines: refused once their total passes 16 KiB.
    Raw r(run.port());
    ASSERT_TRUE(r.ok());
    r.send("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n");
    std::string lines;
    for (int i = 0; i < 1000; ++i) lines += "X-" + std::to_string(i) + ": a\r\n";
    size_t sent = 0;
    const auto t0 = Clock::now();
    for (int i = 0; i < 200 && ms_since(t0) < 5000; ++i) {  // at most 2.8 MB
      if (!r.send(lines)) break;
      sent += lines.size();
    }
    const std::string got = r.read_all(2000);
    EXPECT_EQ(status_of(got), 431) << got.substr(0, 200);
    EXPECT_LT(sent, size_t(2'000'000)) << "the server kept reading a flood of headers";
  }
  {  // 65 headers (besides Host): too many, though small.
    Raw r(run.port());
    std::string req = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n";
    for (int i = 0; i < 64; ++i) req += "X-" + std::to_string(i) + ": a\r\n";
    r.send(req + "\r\n");
    const std::string got = r.read_all(2000);
    EXPECT_EQ(status_of(got), 431) << got;
    EXPECT_NE(got.find("too many request headers"), std::string::npos);
  }
  {  // 63 besides Host: served.
    Raw r(run.port());
    std::string req = "GET /style.css HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
    for (int i = 0; i < 62; ++i) req += "X-" + std::to_string(i) + ": a\r\n";
    r.send(req + "\r\n");
    EXPECT_EQ(status_of(r.read_all(2000)), 200);
  }
  {  // One long header line.
    Raw r(run.port());
    r.send("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Long: " + std::string(9000, 'a') + "\r\n\r\n");
    EXPECT_EQ(status_of(r.read_all(2000)), 431);
  }
}

TEST(Server, IdleConnectionsDoNotDelayACheapQuery) {
  viewer::ServeLimits limits;
  limits.idle_timeout_ms = 60'000;  // so they stay: only the cap and eviction can help
  Running run(graph_of({"....", "....", "...."}), "tiny.map", limits);
  std::vector<std::unique_ptr<Raw>> idle;
  for (int i = 0; i < 600; ++i) {
    idle.push_back(std::make_unique<Raw>(run.port()));
    if (!idle.back()->ok()) break;
  }
  ASSERT_EQ(idle.size(), 600u);
  ASSERT_TRUE(wait_for([&] { return run.server().stats().accepted >= 600; }, 5000));
  std::vector<double> times;
  for (int i = 0; i < 20; ++i) {
    auto c = run.client();
    const auto t0 = Clock::now();
    const auto res = c.Get("/api/paths?start=0,0&goal=3,2&k=2");
    times.push_back(ms_since(t0));
    EXPECT_TRUE(res && res->status == 200);
  }
  std::sort(times.begin(), times.end());
  const auto st = run.server().stats();
  EXPECT_LE(st.connections, limits.max_connections);
  EXPECT_GE(st.evicted, 600 - limits.max_connections);
  EXPECT_LT(times[10], 500) << "median of 20 cheap queries behind 600 idle connections";
  std::printf("600 idle connections: cheap query median %.2f ms, max %.2f ms; %zu evicted\n",
              times[10], times.back(), st.evicted);
}

TEST(Server, SlowQueriesDoNotDelayACheapQuery) {
  viewer::ServeLimits limits;
  limits.max_time_limit_ms = 10'000;
  Running run(pillars(), "pillars.map", limits);
  // 16 slow queries at once, from 16 connections: at most threads - threads/4 = 6 run long,
  // the others are cut with 503 (or wait), and two workers stay for short work.
  std::vector<std::unique_ptr<Raw>> slow;
  for (int i = 0; i < 16; ++i) {
    slow.push_back(std::make_unique<Raw>(run.port()));
    ASSERT_TRUE(slow.back()->send(get_request(kSlowQuery)));
  }
  // Until the long searches hold their workers (the rest are queued or cut).
  for (int i = 0; i < 20000 && run.server().stats().running < 5; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::vector<double> times;
  int ok = 0;
  for (int i = 0; i < 20; ++i) {
    auto c = run.client();
    const auto t0 = Clock::now();
    const auto res = c.Get(kCheapQuery);
    times.push_back(ms_since(t0));
    if (res && res->status == 200) ++ok;
  }
  std::sort(times.begin(), times.end());
  const size_t fast =
      size_t(std::count_if(times.begin(), times.end(), [](double t) { return t < 100; }));
  const auto st = run.server().stats();
  EXPECT_EQ(ok, 20);
  EXPECT_GE(fast, 10u) << "cheap queries under 100 ms, of 20 (median " << times[10] << " ms)";
  EXPECT_GE(st.running, 5u) << "the long searches were cut too eagerly";
  EXPECT_GE(st.busy, 1u);
  int busy503 = 0;
  for (auto& r : slow) {
    const std::string got = r->read_all(1);
    if (status_of(got) == 503) ++busy503;
  }
  EXPECT_GE(busy503, 1);
  std::printf(
      "16 slow queries: cheap query median %.2f ms, max %.2f ms, %zu/20 under 100 ms; "
      "%zu long searches running, %zu cut with 503\n",
      times[10], times.back(), fast, st.running, st.busy);
}

TEST(Server, AnAbandonedSearchIsCancelled) {
  viewer::ServeLimits limits;
  limits.max_time_limit_ms = 600'000;
  Running run(pillars(), "pillars.map", limits);
  {
    Raw r(run.port());
    r.send(get_request(kSlowQuery));
    ASSERT_TRUE(wait_for([&] { return run.server().stats().running == 1; }, 3000));
  }  // the client goes away
  const auto t0 = Clock::now();
  EXPECT_TRUE(wait_for([&] { return run.server().stats().running == 0; }, 2000));
  EXPECT_EQ(run.server().stats().abandoned, 1u);
  std::printf("abandoned search cancelled %.1f ms after its client closed\n", ms_since(t0));
}

// What the viewer's Cancel button does: fetch() aborted with an AbortController drops the
// request's connection (a FIN, or a reset), with the browser's headers. Each way, the search is
// cancelled at once, and the server goes on answering.
TEST(Server, AnAbortedFetchCancelsItsSearch) {
  viewer::ServeLimits limits;
  limits.max_time_limit_ms = 600'000;
  Running run(pillars(), "pillars.map", limits);
  const std::string browser =
      "Origin: http://127.0.0.1\r\nSec-Fetch-Site: same-origin\r\nSec-Fetch-Mode: cors\r\n";
  for (const bool rst : {false, true}) {
    const size_t before = run.server().stats().abandoned;
    Raw r(run.port());
    ASSERT_TRUE(r.send(get_request(kSlowQuery, browser)));
    ASSERT_TRUE(wait_for([&] { return run.server().stats().running == 1; }, 3000));
    const auto t0 = Clock::now();
    if (rst)
      r.reset();
    else
      r.close();
    EXPECT_TRUE(wait_for([&] { return run.server().stats().running == 0; }, 2000));
    const double ms = ms_since(t0);
    EXPECT_LT(ms, 1000);
    EXPECT_EQ(run.server().stats().abandoned, before + 1);
    std::printf("a search whose client %s was cancelled %.1f ms later\n",
                rst ? "reset its connection" : "closed its connection", ms);
  }
  auto c = run.client();
  const auto res = c.Get(kCheapQuery);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
}

TEST(Server, TheQueueIsBounded) {
  viewer::ServeLimits limits;
  limits.max_time_limit_ms = 600'000;
  limits.threads = 1;
  limits.max_queue = 2;
  limits.long_search_ms = 60'000;  // nothing is cut: only the queue bound acts
  Running run(pillars(), "pillars.map", limits);
  std::vector<std::unique_ptr<Raw>> clients;
  for (int i = 0; i < 6; ++i) {
    clients.push_back(std::make_unique<Raw>(run.port()));
    clients.back()->send(get_request(kSlowQuery));
    if (i == 0) {
      ASSERT_TRUE(wait_for([&] { return run.server().stats().running == 1; }, 3000));
    }
  }
  int refused = 0;
  for (auto& c : clients) {
    const std::string got = c->read_all(300);
    if (status_of(got) == 503) {
      ++refused;
      EXPECT_NE(got.find("Retry-After: 1"), std::string::npos);
    }
  }
  EXPECT_EQ(refused, 3);  // one runs, two wait
  EXPECT_EQ(run.server().stats().queue_full, 3u);
}

TEST(Server, HeadAnswersWithoutSearching) {
  viewer::ServeLimits limits;
  limits.max_time_limit_ms = 600'000;
  Running run(pillars(), "pillars.map", limits);
  Raw r(run.port());
  const auto t0 = Clock::now();
  r.send("HEAD " + std::string(kSlowQuery) + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  const std::string got = r.read_answers(1, 2000);
  EXPECT_LT(ms_since(t0), 1000);
  EXPECT_EQ(status_of(got), 200) << got;
  EXPECT_NE(got.find("Content-Type: application/json"), std::string::npos);
  EXPECT_EQ(got.substr(got.size() - 4), "\r\n\r\n") << "a HEAD answer has no body";
  // A bad one says why in its status only; the map's head says its length.
  r.send(
      "HEAD /api/paths?start=0,0 HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"
      "HEAD /api/map HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  const std::string two = r.read_answers(2, 2000);
  EXPECT_EQ(Raw::answers(two), 2u);
  EXPECT_EQ(status_of(two), 400);
  EXPECT_NE(two.find("Content-Length: "), std::string::npos);
  EXPECT_EQ(run.server().stats().searches, 0u);
}

TEST(Server, CrossSiteRequestsAreRefused) {
  Running run(graph_of({"...", "...", "..."}), "tiny.map");
  auto c = run.client();
  const std::string self = "http://127.0.0.1:" + std::to_string(run.port());
  const auto with = [&](httplib::Headers h) {
    const auto res = c.Get("/api/map", h);
    return res ? res->status : -1;
  };
  EXPECT_EQ(with({{"Origin", "http://evil.example"}}), 403);
  EXPECT_EQ(with({{"Origin", "null"}}), 403);
  EXPECT_EQ(with({{"Origin", "http://127.0.0.1:1"}}), 403);  // another port: another site's app
  EXPECT_EQ(with({{"Sec-Fetch-Site", "cross-site"}}), 403);
  EXPECT_EQ(with({{"Sec-Fetch-Site", "same-site"}}), 403);
  EXPECT_EQ(with({{"Origin", self}}), 200);
  EXPECT_EQ(with({{"Sec-Fetch-Site", "same-origin"}}), 200);
  EXPECT_EQ(with({{"Sec-Fetch-Site", "none"}}), 200);  // typed in the address bar
  EXPECT_EQ(with({}), 200);                            // curl
}

TEST(Server, LargeBodiesAreSharedAndCompressedOnce) {
  // A 2000x2000 map: its /api/map body is 4 MB.
  std::vector<std::string> rows(2000, std::string(2000, '.'));
  for (int y = 100; y < 1900; y += 200) rows[size_t(y)].replace(100, 1800, std::string(1800, '@'));
  Running run(graph_of(rows), "big.map");
  auto c = run.client();
  c.set_decompress(false);
  const auto plain = c.Get("/api/map", {{"Accept-Encoding", "identity"}});
  ASSERT_TRUE(plain);
  ASSERT_EQ(plain->status, 200);
  EXPECT_GT(plain->body.size(), 4'000'000u);
  EXPECT_EQ(plain->get_header_value("Vary"), "Accept-Encoding");
  double gz_ms = 0, plain_ms = 0;
  std::string gz;
  for (int i = 0; i < 10; ++i) {
    auto t0 = Clock::now();
    const auto z = c.Get("/api/map", {{"Accept-Encoding", "gzip, deflate, br"}});
    gz_ms += ms_since(t0);
    ASSERT_TRUE(z);
    EXPECT_EQ(z->get_header_value("Content-Encoding"), "gzip");
    gz = z->body;
    t0 = Clock::now();
    const auto p = c.Get("/api/map", {{"Accept-Encoding", "identity"}});
    plain_ms += ms_since(t0);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->body.size(), plain->body.size());
  }
  EXPECT_LT(gz.size(), plain->body.size() / 20);
  EXPECT_EQ(io::Json::parse(plain->body)["rows"].size(), 2000u);
  EXPECT_LT(gz_ms / 10, 1000) << "gzip must not be redone per request";
  // The gzip decodes to the same bytes.
  auto d = run.client();
  const auto decoded = d.Get("/api/map", {{"Accept-Encoding", "gzip"}});
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->body, plain->body);
  std::printf("/api/map of 2000x2000 (%zu bytes, gzip %zu): %.2f ms gzip, %.2f ms plain\n",
              plain->body.size(), gz.size(), gz_ms / 10, plain_ms / 10);
}

TEST(Server, InvalidUtf8AndBadEscapesAreClientErrors) {
  Running run(graph_of({"...", "...", "..."}), "tiny.map");
  auto c = run.client();
  EXPECT_EQ(get_json(c, "/%ff", 404)["error"].get<std::string>().find("no such page"), 0u);
  EXPECT_NE(bad(c, "/api/paths?start=%ff&goal=1,1").find("not valid UTF-8"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?%c0%af=1").find("not valid UTF-8"), std::string::npos);
  EXPECT_NE(bad(c, "/api/paths?start=%zz").find("percent escape"), std::string::npos);
  EXPECT_NE(bad(c, "/%e").find("percent escape"), std::string::npos);
  // Valid UTF-8 that is no cell is the usual message, echoed intact.
  EXPECT_NE(bad(c, "/api/paths?start=%C3%A9&goal=1,1").find("found '\xC3\xA9'"), std::string::npos);
}

TEST(Server, PipelinedRequestsAreAllAnswered) {
  Running run(graph_of({"...", ".@.", "..."}), "tiny.map");
  Raw r(run.port());
  r.send(get_request("/api/paths?start=0,1&goal=2,1&k=1") + get_request("/style.css") +
         get_request("/nope") + get_request("/api/map", "Connection: close\r\n") +
         get_request("/after-close"));
  const std::string got = r.read_all(3000);
  EXPECT_EQ(Raw::answers(got), 4u) << got;
  EXPECT_TRUE(r.closed());
  const size_t a = got.find("HTTP/1.1 200"), b = got.find("HTTP/1.1 200", a + 1),
               n = got.find("HTTP/1.1 404"), m = got.find("HTTP/1.1 200", n);
  EXPECT_TRUE(a < b && b < n && n < m && m != std::string::npos) << got;
  // A malformed request in a pipeline: what came before is answered, then the connection closes.
  Raw q(run.port());
  q.send(get_request("/style.css") + "GARBAGE\r\n\r\n" + get_request("/style.css"));
  const std::string got2 = q.read_all(3000);
  EXPECT_EQ(Raw::answers(got2), 2u) << got2;
  EXPECT_NE(got2.find("HTTP/1.1 400"), std::string::npos);
  EXPECT_TRUE(q.closed());
}

TEST(Server, AnEmptyHostIsRefused) {
  viewer::ViewerServer s(graph_of({"..."}), {"line.map", std::nullopt, 0});
  try {
    s.bind("", 0);
    FAIL() << "bind(\"\") succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

TEST(Server, RespondWithoutSockets) {
  viewer::ViewerServer s(graph_of({"...", ".@.", "..."}), {"tiny.map", std::nullopt, 0});
  viewer::HttpRequest req;
  const std::string bytes = get_request("/api/paths?start=0,1&goal=2,1");
  const viewer::HttpParse p = viewer::parse_http_request(bytes, {}, req);
  ASSERT_EQ(p.state, viewer::HttpParse::State::complete);
  EXPECT_EQ(p.consumed, bytes.size());
  const viewer::HttpResponse r = s.respond(req);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(Json::parse(r.body_view())["paths"].size(), 2u);
  // Incomplete, then each bound.
  EXPECT_EQ(viewer::parse_http_request("GET / HTTP/1.1\r\nHost: x\r\n", {}, req).state,
            viewer::HttpParse::State::incomplete);
  EXPECT_EQ(viewer::parse_http_request("GET / HTTP/1.1\r\n\r\n", {}, req).status, 400);  // no Host
  EXPECT_EQ(viewer::parse_http_request("GET / HTTP/2.0\r\n\r\n", {}, req).status, 505);
  EXPECT_EQ(viewer::parse_http_request(
                "GET / HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n", {}, req)
                .status,
            501);
  EXPECT_EQ(viewer::parse_http_request("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 5000\r\n\r\n",
                                       {}, req)
                .status,
            413);
  EXPECT_EQ(viewer::parse_http_request("GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n", {}, req)
                .status,
            414);
}

}  // namespace
}  // namespace taut
