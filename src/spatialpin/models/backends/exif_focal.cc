#include "spatialpin/models/backends/exif_focal.h"

#include <cstdint>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

// Bounds-checked reads from the TIFF block in its byte order.
class Tiff {
 public:
  Tiff(const std::string& b, size_t start, size_t size, const std::string& what)
      : b_(b), start_(start), size_(size), what_(what) {
    if (size < 8) Fail("TIFF header truncated");
    const std::string order = b.substr(start, 2);
    if (order == "II") little_ = true;
    else if (order == "MM") little_ = false;
    else Fail("bad TIFF byte order mark");
    if (U16(2) != 42) Fail("bad TIFF magic");
  }
  [[noreturn]] void Fail(const std::string& why) const { throw Error(fmt::format("{}: Exif: {}", what_, why)); }
  uint32_t U16(size_t off) const { return uint32_t(Int(off, 2)); }
  uint32_t U32(size_t off) const { return uint32_t(Int(off, 4)); }

  // Offset of the IFD entry's value for `tag`, or 0 when absent. `type` gets its TIFF type.
  size_t Find(size_t ifd, uint16_t tag, uint32_t* type) const {
    const uint32_t n = U16(ifd);
    for (uint32_t i = 0; i < n; ++i) {
      const size_t e = ifd + 2 + 12 * i;
      if (U16(e) != tag) continue;
      *type = U16(e + 2);
      const uint32_t count = U32(e + 4);
      const size_t unit = (*type == 3) ? 2 : (*type == 4) ? 4 : (*type == 5) ? 8 : 1;
      return unit * count <= 4 ? e + 8 : U32(e + 8);
    }
    return 0;
  }
  // The tag as a number (SHORT, LONG or RATIONAL).
  std::optional<double> Number(size_t ifd, uint16_t tag) const {
    uint32_t type = 0;
    const size_t at = Find(ifd, tag, &type);
    if (!at) return std::nullopt;
    if (type == 3) return U16(at);
    if (type == 4) return U32(at);
    if (type == 5) {
      const uint32_t den = U32(at + 4);
      if (den == 0) return std::nullopt;
      return double(U32(at)) / den;
    }
    Fail(fmt::format("tag 0x{:04X} has unexpected type {}", tag, type));
  }

 private:
  uint64_t Int(size_t off, int n) const {
    if (off + n > size_) Fail("offset beyond the Exif block");
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) {
      const uint64_t byte = uint8_t(b_[start_ + off + (little_ ? n - 1 - i : i)]);
      v = (v << 8) | byte;
    }
    return v;
  }
  const std::string& b_;
  size_t start_, size_;
  std::string what_;
  bool little_ = true;
};

}  // namespace

ExifFocal ReadExifFocal(const std::string& jpeg, const std::string& what) {
  if (jpeg.size() < 4 || uint8_t(jpeg[0]) != 0xFF || uint8_t(jpeg[1]) != 0xD8)
    throw Error(what + ": not a JPEG (no SOI marker), so no EXIF");
  size_t p = 2;
  while (p + 4 <= jpeg.size() && uint8_t(jpeg[p]) == 0xFF) {
    const uint8_t marker = uint8_t(jpeg[p + 1]);
    if (marker == 0xDA || marker == 0xD9) break;  // image data: no more metadata
    const size_t len = (uint8_t(jpeg[p + 2]) << 8) | uint8_t(jpeg[p + 3]);
    if (len < 2 || p + 2 + len > jpeg.size()) throw Error(what + ": truncated JPEG segment");
    if (marker == 0xE1 && len >= 8 && jpeg.compare(p + 4, 6, std::string("Exif\0\0", 6)) == 0) {
      const Tiff t(jpeg, p + 10, len - 8, what);
      ExifFocal f;
      uint32_t type = 0;
      const size_t ifd0 = t.U32(4);
      const size_t exif_at = t.Find(ifd0, 0x8769, &type);
      if (!exif_at) return f;
      const size_t exif = t.U32(exif_at);
      f.focal_length_mm = t.Number(exif, 0x920A);
      f.focal_35mm = t.Number(exif, 0xA405);
      if (f.focal_35mm && *f.focal_35mm == 0) f.focal_35mm.reset();
      f.focal_plane_x_res = t.Number(exif, 0xA20E);
      if (const auto unit = t.Number(exif, 0xA210)) {
        const double mm[] = {0, 0, 25.4, 10, 1, 0.001};
        if (*unit >= 2 && *unit <= 5) f.focal_plane_unit_mm = mm[int(*unit)];
      }
      f.pixel_x_dimension = t.Number(exif, 0xA002);
      return f;
    }
    p += 2 + len;
  }
  return {};
}

}  // namespace spatialpin
