// image.cpp: PNM (P2, P3, P5, P6) and PNG (libspng) decoding into one Image type.
#include "taut/io/image.hpp"

#include <spng.h>

#include <cctype>
#include <memory>

#include "taut/errors.hpp"
#include "taut/io/input_file.hpp"
#include "taut/io/movingai.hpp"

namespace taut::io {

namespace {

void check_size(long long w, long long h, const std::string& name, int line) {
  if (w < 1 || h < 1)
    throw InputError(name, line,
                     "image has no pixels (" + std::to_string(w) + " x " + std::to_string(h) + ")");
  if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxMapCells)
    throw InputError(name, line,
                     "image of " + std::to_string(w) + " x " + std::to_string(h) +
                         " pixels is larger than supported (sides up to " +
                         std::to_string(kMaxImageSide) + ", at most " +
                         std::to_string(kMaxMapCells) + " pixels)");
}

// Deflate cannot expand data more than 1032 to 1 (two 1-bit codes per 258-byte match).
constexpr long long kMaxDeflateRatio = 1032;

// Reads the PNM header and plain-format samples, tracking the line for messages.
class PnmReader {
 public:
  PnmReader(std::string_view d, const std::string& name) : d_(d), name_(name) {}

  // Skips whitespace and comments; a header needs at least one whitespace between fields.
  void skip_space() {
    while (pos_ < d_.size()) {
      const char c = d_[pos_];
      if (c == '#') {
        while (pos_ < d_.size() && d_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        if (c == '\n') ++line_;
        ++pos_;
      } else {
        break;
      }
    }
  }

  long long number(const char* what) {
    skip_space();
    if (pos_ >= d_.size())
      throw InputError(name_, line_, std::string("file ends where ") + what + " was expected");
    if (!std::isdigit(static_cast<unsigned char>(d_[pos_])))
      throw InputError(name_, line_,
                       std::string("expected ") + what + " (a decimal number), found '" +
                           printable(d_[pos_]) + "'");
    long long v = 0;
    while (pos_ < d_.size() && std::isdigit(static_cast<unsigned char>(d_[pos_]))) {
      v = v * 10 + (d_[pos_] - '0');
      if (v > (1LL << 40)) throw InputError(name_, line_, std::string(what) + " is too large");
      ++pos_;
    }
    return v;
  }

  size_t& pos() { return pos_; }
  int line() const { return line_; }

  static std::string printable(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 32 && u < 127) return std::string(1, c);
    static const char* hex = "0123456789abcdef";
    return std::string("\\x") + hex[u >> 4] + hex[u & 15];
  }

 private:
  std::string_view d_;
  const std::string& name_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

Image parse_pnm(std::string_view data, const std::string& name) {
  if (data.size() < 2 || data[0] != 'P' ||
      (data[1] != '2' && data[1] != '3' && data[1] != '5' && data[1] != '6'))
    throw InputError(name, 1, "not a PGM/PPM image (expected magic P2, P3, P5 or P6)");
  const bool plain = data[1] == '2' || data[1] == '3';
  Image img;
  img.channels = (data[1] == '3' || data[1] == '6') ? 3 : 1;
  PnmReader r(data, name);
  r.pos() = 2;
  if (r.pos() < data.size() && !std::isspace(static_cast<unsigned char>(data[2])) && data[2] != '#')
    throw InputError(name, 1, "expected whitespace after the magic number");
  const long long w = r.number("the width");
  const long long h = r.number("the height");
  const long long maxval = r.number("the maximum value");
  check_size(w, h, name, r.line());
  if (maxval < 1 || maxval > 65535)
    throw InputError(name, r.line(),
                     "maximum value must be 1..65535, got " + std::to_string(maxval));
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.max_value = static_cast<int>(maxval);
  const size_t count = static_cast<size_t>(w) * h * img.channels;
  // Every plain sample takes a digit and a separator: a header claiming more pixels than the
  // file can hold is refused before the samples are allocated.
  if (plain && (data.size() - r.pos()) / 2 < count)
    throw InputError(name, r.line(),
                     "truncated pixel data: " + std::to_string(w) + " x " + std::to_string(h) +
                         " pixels need at least " + std::to_string(2 * count) +
                         " bytes of plain samples, the file has " +
                         std::to_string(data.size() - r.pos()) + " after the header");
  if (plain) {
    img.samples.resize(count);
    for (size_t i = 0; i < count; ++i) {
      const long long v = r.number("a pixel value");
      if (v > maxval)
        throw InputError(name, r.line(),
                         "pixel value " + std::to_string(v) + " exceeds the maximum value " +
                             std::to_string(maxval));
      img.samples[i] = static_cast<uint16_t>(v);
    }
    return img;
  }
  // Binary: exactly one whitespace byte separates the header from the samples.
  size_t& pos = r.pos();
  if (pos >= data.size() || !std::isspace(static_cast<unsigned char>(data[pos])))
    throw InputError(name, r.line(), "expected one whitespace byte after the maximum value");
  ++pos;
  const size_t bytes = maxval > 255 ? 2 : 1;
  if (data.size() - pos < count * bytes)
    throw InputError(name, 0,
                     "truncated pixel data: " + std::to_string(w) + " x " + std::to_string(h) +
                         " pixels need " + std::to_string(count * bytes) + " bytes, the file has " +
                         std::to_string(data.size() - pos));
  img.samples.resize(count);
  const auto* p = reinterpret_cast<const unsigned char*>(data.data() + pos);
  for (size_t i = 0; i < count; ++i) {
    const unsigned v = bytes == 2 ? (unsigned{p[2 * i]} << 8 | p[2 * i + 1]) : p[i];
    if (v > maxval)
      throw InputError(name, 0,
                       "pixel " + std::to_string(i / img.channels) + " has value " +
                           std::to_string(v) + " above the maximum value " +
                           std::to_string(maxval));
    img.samples[i] = static_cast<uint16_t>(v);
  }
  return img;
}

Image decode_png(std::string_view data, const std::string& name) {
  std::unique_ptr<spng_ctx, void (*)(spng_ctx*)> ctx(spng_ctx_new(0), spng_ctx_free);
  if (!ctx) throw InputError(name, 0, "out of memory creating the PNG decoder");
  auto fail = [&](int err, const char* what) {
    // Reading from memory, an I/O error (a negative code) can only mean the data ran out.
    return InputError(name, 0,
                      std::string("bad PNG image (") + what +
                          "): " + (err < 0 ? "the file is truncated" : spng_strerror(err)));
  };
  spng_set_image_limits(ctx.get(), kMaxImageSide, kMaxImageSide);
  spng_set_chunk_limits(ctx.get(), size_t{64} << 20, size_t{64} << 20);
  if (int e = spng_set_png_buffer(ctx.get(), data.data(), data.size())) throw fail(e, "buffer");
  spng_ihdr ihdr{};
  if (int e = spng_get_ihdr(ctx.get(), &ihdr)) throw fail(e, "header");
  check_size(ihdr.width, ihdr.height, name, 0);
  {
    // The filtered rows the compressed data must expand to: more than deflate can give from a
    // file of this size means a false header, refused before any image memory is allocated.
    static constexpr int kChannels[7] = {1, 0, 3, 1, 2, 0, 4};  // by PNG colour type
    const int channels = ihdr.color_type <= 6 ? kChannels[ihdr.color_type] : 4;
    const long long row_bits = static_cast<long long>(ihdr.width) * channels * ihdr.bit_depth;
    const long long raw = static_cast<long long>(ihdr.height) * (1 + (row_bits + 7) / 8);
    if (raw > kMaxDeflateRatio * static_cast<long long>(data.size()))
      throw InputError(name, 0,
                       "bad PNG image: " + std::to_string(ihdr.width) + " x " +
                           std::to_string(ihdr.height) + " pixels cannot be compressed into " +
                           std::to_string(data.size()) +
                           " bytes (the file is truncated or corrupt)");
  }
  spng_trns trns{};
  // Looking for tRNS reads every chunk before the pixel data; a failure there leaves the decoder
  // unusable, so it is reported here rather than as a confusing state error later.
  const int trns_error = spng_get_trns(ctx.get(), &trns);
  if (trns_error != 0 && trns_error != SPNG_ECHUNKAVAIL) throw fail(trns_error, "chunks");
  const bool has_trns = trns_error == 0;
  const bool deep = ihdr.bit_depth == 16;
  const int fmt = deep ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
  Image img;
  img.width = static_cast<int>(ihdr.width);
  img.height = static_cast<int>(ihdr.height);
  img.max_value = deep ? 65535 : 255;
  const bool grey = ihdr.color_type == SPNG_COLOR_TYPE_GRAYSCALE ||
                    ihdr.color_type == SPNG_COLOR_TYPE_GRAYSCALE_ALPHA;
  img.has_alpha = ihdr.color_type == SPNG_COLOR_TYPE_GRAYSCALE_ALPHA ||
                  ihdr.color_type == SPNG_COLOR_TYPE_TRUECOLOR_ALPHA || has_trns;
  // Keep only the channels the image has (a grey map stays one sample per pixel); the decoder
  // always expands to RGBA, and grey has R = G = B.
  img.channels = grey ? (img.has_alpha ? 2 : 1) : (img.has_alpha ? 4 : 3);
  const size_t w = img.width;
  img.samples.resize(w * img.height * img.channels);
  auto keep = [&](const unsigned char* rgba, uint32_t y) {
    uint16_t* out = img.samples.data() + size_t{y} * w * img.channels;
    for (size_t x = 0; x < w; ++x) {
      uint16_t px[4];
      for (int c = 0; c < 4; ++c)
        px[c] = deep ? reinterpret_cast<const uint16_t*>(rgba)[4 * x + c]  // host-endian
                     : rgba[4 * x + c];
      if (grey) {
        *out++ = px[0];
        if (img.has_alpha) *out++ = px[3];
      } else {
        for (int c = 0; c < img.channels; ++c) *out++ = px[c];
      }
    }
  };
  const size_t row_bytes = w * 4 * (deep ? 2 : 1);
  if (ihdr.interlace_method != SPNG_INTERLACE_NONE) {
    // Interlaced rows arrive pass by pass: decode the whole image at once.
    size_t size = 0;
    if (int e = spng_decoded_image_size(ctx.get(), fmt, &size)) throw fail(e, "size");
    std::vector<unsigned char> buf(size);
    if (int e = spng_decode_image(ctx.get(), buf.data(), buf.size(), fmt, SPNG_DECODE_TRNS))
      throw fail(e, "pixel data");
    for (uint32_t y = 0; y < ihdr.height; ++y) keep(buf.data() + y * row_bytes, y);
    return img;
  }
  // Row by row, so that a large map needs one RGBA row besides its samples.
  if (int e =
          spng_decode_image(ctx.get(), nullptr, 0, fmt, SPNG_DECODE_TRNS | SPNG_DECODE_PROGRESSIVE))
    throw fail(e, "pixel data");
  std::vector<unsigned char> row(row_bytes);
  int e = 0;
  for (uint32_t y = 0; y < ihdr.height; ++y) {
    spng_row_info info{};
    if ((e = spng_get_row_info(ctx.get(), &info))) break;
    e = spng_decode_row(ctx.get(), row.data(), row.size());
    if (e && e != SPNG_EOI) break;
    keep(row.data(), info.row_num);
    if (e == SPNG_EOI) break;
  }
  if (e != SPNG_EOI) throw fail(e ? e : SPNG_EOI, "pixel data");
  return img;
}

Image decode_image(std::string_view data, const std::string& name) {
  static constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);
  if (data.substr(0, 8) == kPngSignature) return decode_png(data, name);
  if (data.size() >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '7') {
    if (data[1] == '1' || data[1] == '4' || data[1] == '7')
      throw InputError(name, 1,
                       std::string("unsupported Netpbm variant P") + data[1] +
                           " (expected PGM P2/P5 or PPM P3/P6)");
    return parse_pnm(data, name);
  }
  if (data.empty()) throw InputError(name, 0, "image file is empty");
  throw InputError(name, 0, "unsupported image format (expected PGM P2/P5, PPM P3/P6 or PNG)");
}

Image read_image(const std::string& path) {
  return decode_image(read_file_capped(path, kMaxImageFileBytes, "an image"), path);
}

}  // namespace taut::io
