// ros_map.cpp: ROS map_server YAML metadata, occupancy values per nav2_map_server, and the grid.
#include "taut/io/ros_map.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>

#include "taut/errors.hpp"
#include "taut/io/input_file.hpp"
#include "taut/io/movingai.hpp"

namespace taut::io {

namespace {

constexpr const char* kRequiredKeys =
    "image, resolution, origin, negate, occupied_thresh, free_thresh";

int line_of(const YAML::Node& n) {
  return n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
}

class YamlDoc {
 public:
  YamlDoc(const YAML::Node& root, const std::string& name) : root_(root), name_(name) {}

  YAML::Node required(const char* key) const {
    const YAML::Node n = root_[key];
    if (!n.IsDefined())
      throw InputError(
          name_, 0,
          std::string("missing key '") + key + "' (a map_server YAML needs " + kRequiredKeys + ")");
    if (n.IsNull())
      throw InputError(name_, line_of(n), std::string("key '") + key + "' has no value");
    return n;
  }

  std::string scalar(const YAML::Node& n, const char* key) const {
    if (!n.IsScalar())
      throw InputError(name_, line_of(n), std::string("key '") + key + "' must be a single value");
    return n.Scalar();
  }

  double number(const YAML::Node& n, const char* key) const {
    const std::string s = scalar(n, key);
    double v = 0;
    const char* first = s.data();
    const char* last = s.data() + s.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last || !std::isfinite(v))
      throw InputError(name_, line_of(n),
                       std::string("key '") + key + "' must be a finite number, got '" + s + "'");
    return v;
  }

  const std::string& name() const { return name_; }

 private:
  const YAML::Node& root_;
  const std::string& name_;
};

bool parse_negate(const YamlDoc& doc, const YAML::Node& n) {
  const std::string s = doc.scalar(n, "negate");
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc() && ptr == s.data() + s.size()) return v != 0;  // map_server: as<int>
  static const char* kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const char* kFalse[] = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
  for (const char* t : kTrue)
    if (s == t) return true;
  for (const char* f : kFalse)
    if (s == f) return false;
  throw InputError(doc.name(), line_of(n),
                   "key 'negate' must be 0, 1, true or false, got '" + s + "'");
}

}  // namespace

std::string_view to_string(RosMapMode mode) {
  switch (mode) {
    case RosMapMode::trinary:
      return "trinary";
    case RosMapMode::scale:
      return "scale";
    case RosMapMode::raw:
      return "raw";
  }
  return "?";
}

RosMapMetadata parse_ros_map_yaml(std::string_view text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp gives this one the message "bad file".
    throw InputError(
        name, e.mark.line >= 0 ? e.mark.line + 1 : 0,
        "YAML syntax error: nested deeper than " + std::to_string(e.depth()) + " levels");
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(name, root.IsDefined() ? line_of(root) : 0,
                     std::string("expected a map_server YAML mapping with keys ") + kRequiredKeys);
  const YamlDoc doc(root, name);
  RosMapMetadata m;
  try {
    const YAML::Node image = doc.required("image");
    m.image = doc.scalar(image, "image");
    m.image_line = line_of(image);
    if (m.image.empty()) throw InputError(name, m.image_line, "key 'image' is empty");
    const std::filesystem::path img(m.image);
    const std::filesystem::path dir = std::filesystem::path(name).parent_path();
    m.image_path = (img.is_absolute() || dir.empty()) ? img.string() : (dir / img).string();

    const YAML::Node res = doc.required("resolution");
    m.resolution = doc.number(res, "resolution");
    if (!(m.resolution > 0))
      throw InputError(name, line_of(res), "key 'resolution' must be > 0 (metres per pixel)");

    const YAML::Node origin = doc.required("origin");
    if (!origin.IsSequence() || origin.size() != 3)
      throw InputError(
          name, line_of(origin),
          "key 'origin' must be a list of 3 numbers [x, y, yaw]" +
              (origin.IsSequence() ? ", got " + std::to_string(origin.size()) + " elements"
                                   : std::string()));
    m.origin_x = doc.number(origin[0], "origin");
    m.origin_y = doc.number(origin[1], "origin");
    m.origin_yaw = doc.number(origin[2], "origin");

    m.negate = parse_negate(doc, doc.required("negate"));

    const YAML::Node occ = doc.required("occupied_thresh");
    m.occupied_thresh = doc.number(occ, "occupied_thresh");
    const YAML::Node fr = doc.required("free_thresh");
    m.free_thresh = doc.number(fr, "free_thresh");
    if (m.occupied_thresh < 0 || m.occupied_thresh > 1)
      throw InputError(name, line_of(occ), "key 'occupied_thresh' must be within 0..1");
    if (m.free_thresh < 0 || m.free_thresh > 1)
      throw InputError(name, line_of(fr), "key 'free_thresh' must be within 0..1");
    if (!(m.free_thresh < m.occupied_thresh))
      throw InputError(name, line_of(fr), "key 'free_thresh' must be below occupied_thresh");

    const YAML::Node mode = root["mode"];
    if (mode.IsDefined() && !mode.IsNull()) {
      const std::string s = doc.scalar(mode, "mode");
      if (s == "trinary")
        m.mode = RosMapMode::trinary;
      else if (s == "scale")
        m.mode = RosMapMode::scale;
      else if (s == "raw")
        m.mode = RosMapMode::raw;
      else
        throw InputError(name, line_of(mode),
                         "key 'mode' must be trinary, scale or raw, got '" + s + "'");
    }
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "bad YAML: " + e.msg);
  }
  return m;
}

std::vector<int8_t> occupancy_from_image(const Image& img, const RosMapMetadata& meta) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  std::vector<int8_t> out(n);
  const double maxv = img.max_value;
  // Grey has R = G = B, so its mean of three channels is the grey value itself.
  const bool colour = img.channels >= 3;
  const int alpha_channel = img.channels == 2 ? 1 : (img.channels == 4 ? 3 : -1);
  const bool alpha_in_mean = meta.mode == RosMapMode::trinary && alpha_channel >= 0;
  for (size_t i = 0; i < n; ++i) {
    const uint16_t* p = img.samples.data() + i * img.channels;
    double sum = colour ? static_cast<double>(p[0]) + p[1] + p[2] : 3.0 * p[0];
    int count = 3;
    if (alpha_in_mean) {
      sum += p[alpha_channel];
      count = 4;
    }
    const double shade = sum / count / maxv;
    const double occ = meta.negate ? shade : 1.0 - shade;
    int8_t v;
    switch (meta.mode) {
      case RosMapMode::trinary:
        v = meta.occupied_thresh < occ ? 100 : (occ < meta.free_thresh ? 0 : -1);
        break;
      case RosMapMode::scale:
        if (alpha_channel >= 0 && p[alpha_channel] != img.max_value)
          v = -1;
        else if (meta.occupied_thresh < occ)
          v = 100;
        else if (occ < meta.free_thresh)
          v = 0;
        else
          v = static_cast<int8_t>(std::rint((occ - meta.free_thresh) /
                                            (meta.occupied_thresh - meta.free_thresh) * 100.0));
        break;
      case RosMapMode::raw:
      default: {
        const double r = std::round(shade * 255);
        v = (r >= 0 && r <= 100) ? static_cast<int8_t>(r) : int8_t{-1};
        break;
      }
    }
    out[i] = v;
  }
  return out;
}

Grid grid_from_occupancy(int width, int height, const std::vector<int8_t>& occupancy,
                         UnknownCells unknown) {
  std::vector<uint8_t> blocked(occupancy.size());
  for (size_t i = 0; i < occupancy.size(); ++i)
    blocked[i] = occupancy[i] >= 100 || (occupancy[i] < 0 && unknown == UnknownCells::blocked);
  return Grid::from_cells(width, height, blocked);
}

RosMap read_ros_map(const std::string& yaml_path, const RosMapOptions& options) {
  RosMap map;
  map.meta = parse_ros_map_yaml(read_file_capped(yaml_path, kMaxYamlFileBytes, "a map_server YAML"),
                                yaml_path);
  std::string data;
  try {
    data = read_file_capped(map.meta.image_path, kMaxImageFileBytes, "an image");
  } catch (const InputError& e) {
    throw InputError(
        yaml_path, map.meta.image_line,
        "cannot read the image '" + map.meta.image_path + "' named by key 'image': " + e.problem());
  }
  const Image img = decode_image(data, map.meta.image_path);
  map.occupancy = occupancy_from_image(img, map.meta);
  map.grid = grid_from_occupancy(img.width, img.height, map.occupancy, options.unknown);
  map.frame = WorldFrame{map.meta.resolution, map.meta.origin_x, map.meta.origin_y,
                         map.meta.origin_yaw, img.height};
  return map;
}

}  // namespace taut::io
