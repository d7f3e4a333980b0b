#include "gif.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "movingai.hpp"  // InputError

namespace binn::tools {
namespace {

void u16(std::ofstream& o, int v) {
  o.put(static_cast<char>(v & 0xff));
  o.put(static_cast<char>((v >> 8) & 0xff));
}

// GIF's LZW (GIF89a spec, appendix F): variable-width codes from min_code_size + 1 bits, a clear
// code when the table is full at 4096, the data in sub-blocks of at most 255 bytes.
void lzw(std::ofstream& o, const std::vector<std::uint8_t>& data) {
  constexpr int kMin = 8, kClear = 1 << kMin, kEnd = kClear + 1;
  o.put(static_cast<char>(kMin));
  std::vector<std::uint8_t> block;
  std::uint32_t bits = 0;
  int nbits = 0, width = kMin + 1, next = kEnd + 1;
  auto flush_block = [&](bool all) {
    while (block.size() >= 255 || (all && !block.empty())) {
      const std::size_t n = std::min<std::size_t>(255, block.size());
      o.put(static_cast<char>(n));
      o.write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(n));
      block.erase(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n));
    }
  };
  auto emit = [&](int code) {
    bits |= static_cast<std::uint32_t>(code) << nbits;
    nbits += width;
    while (nbits >= 8) {
      block.push_back(static_cast<std::uint8_t>(bits & 0xff));
      bits >>= 8;
      nbits -= 8;
    }
    if (block.size() >= 255) flush_block(false);
  };
  std::vector<std::int16_t> table(4096 * 256, -1);  // (prefix code, next byte) -> code
  std::vector<std::size_t> used;                    // its entries set since the last clear
  emit(kClear);
  int prefix = data.empty() ? -1 : data[0];
  for (std::size_t i = 1; i < data.size(); ++i) {
    const std::uint8_t c = data[i];
    const std::size_t key = static_cast<std::size_t>(prefix) * 256 + c;
    if (table[key] >= 0) {
      prefix = table[key];
      continue;
    }
    emit(prefix);
    if (next < 4096) {
      table[key] = static_cast<std::int16_t>(next++);
      used.push_back(key);
      if (next > (1 << width) && width < 12) ++width;
    } else {  // the table is full: start again
      emit(kClear);
      for (const std::size_t k : used) table[k] = -1;  // (not the whole 2 MB table: a clear every ~3800 codes)
      used.clear();
      next = kEnd + 1;
      width = kMin + 1;
    }
    prefix = c;
  }
  if (prefix >= 0) emit(prefix);
  emit(kEnd);
  if (nbits > 0) block.push_back(static_cast<std::uint8_t>(bits & 0xff));
  flush_block(true);
  o.put(0);  // block terminator
}

}  // namespace

std::uint8_t GifWriter::index_of(int r, int g, int b) {
  auto level = [](int v) { return std::clamp((v * 5 + 127) / 255, 0, 5); };
  const int cr = level(r), cg = level(g), cb = level(b);
  const int cube = cr * 36 + cg * 6 + cb;
  const int grey = std::clamp(((r + g + b) / 3 * 39 + 127) / 255, 0, 39);  // 40 greys, 0 .. 255
  auto d2 = [&](std::uint8_t i) {
    int pr, pg, pb;
    colour_of(i, pr, pg, pb);
    return (pr - r) * (pr - r) + (pg - g) * (pg - g) + (pb - b) * (pb - b);
  };
  const auto ci = static_cast<std::uint8_t>(cube), gi = static_cast<std::uint8_t>(216 + grey);
  return d2(gi) < d2(ci) ? gi : ci;
}

void GifWriter::colour_of(std::uint8_t i, int& r, int& g, int& b) {
  if (i < 216) {
    r = i / 36 * 51;
    g = i / 6 % 6 * 51;
    b = i % 6 * 51;
  } else {
    r = g = b = (i - 216) * 255 / 39;
  }
}

GifWriter::GifWriter(const std::string& file, int width, int height, int delay_centiseconds)
    : file_(file), out_(file, std::ios::binary), w_(width), h_(height), delay_(delay_centiseconds) {
  if (!out_) throw InputError(file + ": cannot write: " + std::strerror(errno));
  out_.write("GIF89a", 6);
  u16(out_, w_);
  u16(out_, h_);
  out_.put(static_cast<char>(0xF7));  // a global colour table of 256 entries, 8 bits per primary
  out_.put(0);
  out_.put(0);
  for (int i = 0; i < 256; ++i) {
    int r, g, b;
    colour_of(static_cast<std::uint8_t>(i), r, g, b);
    out_.put(static_cast<char>(r));
    out_.put(static_cast<char>(g));
    out_.put(static_cast<char>(b));
  }
  // NETSCAPE2.0: loop for ever.
  out_.put(0x21);
  out_.put(static_cast<char>(0xFF));
  out_.put(11);
  out_.write("NETSCAPE2.0", 11);
  out_.put(3);
  out_.put(1);
  u16(out_, 0);
  out_.put(0);
  indices_.resize(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_));
}

void GifWriter::add(const std::uint8_t* pixels, int stride) {
  for (int y = 0; y < h_; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(pixels + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w_; ++x) {
      const std::uint32_t p = row[x];
      indices_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x)] =
          index_of(static_cast<int>((p >> 16) & 0xff), static_cast<int>((p >> 8) & 0xff), static_cast<int>(p & 0xff));
    }
  }
  out_.put(0x21);  // graphic control extension: the frame's delay
  out_.put(static_cast<char>(0xF9));
  out_.put(4);
  out_.put(0);
  u16(out_, delay_);
  out_.put(0);
  out_.put(0);
  out_.put(0x2C);  // image descriptor: the whole screen, the global palette
  u16(out_, 0);
  u16(out_, 0);
  u16(out_, w_);
  u16(out_, h_);
  out_.put(0);
  lzw(out_, indices_);
  ++frames_;
}

void GifWriter::close() {
  out_.put(0x3B);
  out_.flush();
  if (!out_) throw InputError(file_ + ": write failed: " + std::strerror(errno));
  out_.close();
}

}  // namespace binn::tools
