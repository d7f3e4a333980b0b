#pragma once
/// An animated GIF (GIF89a) from RGB frames: binn render --animate. No library: a fixed
/// 256-colour palette (the 6×6×6 colour cube and 40 greys), each pixel its nearest entry, LZW
/// as the format defines it, looped for ever.

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace binn::tools {

class GifWriter {
 public:
  /// @throws InputError when the file cannot be written.
  GifWriter(const std::string& file, int width, int height, int delay_centiseconds);
  /// One frame: width × height pixels 0x00RRGGBB (cairo's RGB24), rows `stride` bytes apart.
  void add(const std::uint8_t* pixels, int stride);
  /// The trailer; @throws InputError when a write failed (a full disk).
  void close();
  int frames() const { return frames_; }

  /// The palette entry nearest to (r, g, b) and the entry's colour (for tests and the encoder).
  static std::uint8_t index_of(int r, int g, int b);
  static void colour_of(std::uint8_t index, int& r, int& g, int& b);

 private:
  std::string file_;
  std::ofstream out_;
  int w_, h_, delay_, frames_{0};
  std::vector<std::uint8_t> indices_;
};

}  // namespace binn::tools
