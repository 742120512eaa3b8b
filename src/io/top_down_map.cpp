#include "itmnav/io/top_down_map.h"


#include <algorithm>
#include <cmath>
#include <cstdio>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "bitmap_font.h"
#include "gdal_runtime.h"

namespace itmnav::io {
namespace {

struct Canvas {
  int w, h;
  std::vector<std::uint8_t> rgb;  // band-interleaved by pixel
  void disc(double cx, double cy, double r, const Rgb& c) {
    const int x0 = static_cast<int>(std::floor(cx - r)), x1 = static_cast<int>(std::ceil(cx + r));
    const int y0 = static_cast<int>(std::floor(cy - r)), y1 = static_cast<int>(std::ceil(cy + r));
    for (int y = std::max(0, y0); y <= std::min(h - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(w - 1, x1); ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
          for (int k = 0; k < 3; ++k) rgb[(std::size_t(y) * w + x) * 3 + k] = c[k];
  }
  void box(int x0, int y0, int x1, int y1, const Rgb& c) {
    for (int y = std::max(0, y0); y < std::min(h, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(w, x1); ++x)
        for (int k = 0; k < 3; ++k) rgb[(std::size_t(y) * w + x) * 3 + k] = c[k];
  }
  /// Text with its top-left corner at (x, y), each font pixel `s` pixels square.
  void text(int x, int y, const std::string& t, int s, const Rgb& c) {
    for (char ch : t) {
      const auto& g = glyph(ch);
      for (int r = 0; r < 7; ++r)
        for (int col = 0; col < 5; ++col)
          if (g[r] & (0x10 >> col)) box(x + col * s, y + r * s, x + (col + 1) * s, y + (r + 1) * s, c);
      x += 6 * s;
    }
  }
  /// Text on a white plate (readable over any terrain).
  void label(int x, int y, const std::string& t, int s) {
    box(x - s, y - s, x + textWidth(t) * s + s, y + 8 * s, {255, 255, 255});
    text(x, y, t, s, {0, 0, 0});
  }
};

std::string roundCaption(double v, const char* unit) {
  char b[32];
  std::snprintf(b, sizeof b, v >= 1 ? "%.0f %s" : "%.1f %s", v, unit);
  return b;
}

/// The largest 1, 2 or 5 times a power of ten not above `target`.
double roundLength(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double k : {5.0, 2.0, 1.0})
    if (k * p <= target) return k * p;
  return p;
}

void decorate(Canvas& cv, double ppm, const std::vector<MapLine>& lines, const std::vector<MapMarker>& markers) {
  const int s = std::max(1, cv.w / 520);  // font pixel
  // Legend: a swatch and the name of each entry, in the order first given.
  std::vector<std::pair<std::string, std::pair<Rgb, bool>>> entries;  // name, colour, is a line
  auto add = [&](const std::string& name, const Rgb& c, bool line) {
    if (name.empty()) return;
    for (const auto& e : entries)
      if (e.first == name) return;
    entries.push_back({name, {c, line}});
  };
  for (const auto& l : lines) add(l.legend, l.colour, true);
  for (const auto& m : markers) add(m.legend, m.colour, false);
  if (!entries.empty()) {
    int width = 0;
    for (const auto& e : entries) width = std::max(width, textWidth(e.first));
    const int row = 10 * s, x0 = 4 * s, y0 = 4 * s;
    cv.box(x0, y0, x0 + (width + 22) * s, y0 + static_cast<int>(entries.size()) * row + 4 * s, {255, 255, 255});
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const int y = y0 + 3 * s + static_cast<int>(k) * row;
      const Rgb& c = entries[k].second.first;
      if (entries[k].second.second) cv.box(x0 + 3 * s, y + 3 * s, x0 + 15 * s, y + 5 * s, c);
      else cv.disc(x0 + 9 * s, y + 3.5 * s, 3 * s, {0, 0, 0}), cv.disc(x0 + 9 * s, y + 3.5 * s, 2 * s, c);
      cv.text(x0 + 19 * s, y, entries[k].first, s, {0, 0, 0});
    }
  }
  // Scale bar, bottom left: black and white halves.
  const double metres = roundLength(0.2 * cv.w / ppm);
  const int len = static_cast<int>(std::lround(metres * ppm)), bx = 6 * s, by = cv.h - 8 * s;
  const std::string caption = metres >= 1 ? roundCaption(metres, "M") : roundCaption(metres * 100, "CM");
  cv.box(bx - 2 * s, by - 12 * s, bx + std::max(len, textWidth(caption) * s) + 2 * s, by + 5 * s, {255, 255, 255});
  cv.box(bx, by, bx + len / 2, by + 3 * s, {0, 0, 0});
  cv.box(bx + len / 2, by, bx + len, by + s, {0, 0, 0});
  cv.box(bx + len - s, by - 3 * s, bx + len, by + 3 * s, {0, 0, 0});
  cv.box(bx, by - 3 * s, bx + s, by + 3 * s, {0, 0, 0});
  cv.text(bx, by - 11 * s, caption, s, {0, 0, 0});
  // North arrow, top right: a filled triangle pointing up, N beneath.
  const int ax = cv.w - 14 * s, ay = 6 * s, ah = 16 * s;
  cv.box(ax - 8 * s, ay - 2 * s, ax + 8 * s, ay + ah + 11 * s, {255, 255, 255});
  for (int y = 0; y < ah; ++y) {
    const int half = static_cast<int>(std::lround(6.0 * s * y / ah));
    cv.box(ax - half, ay + y, ax + half + 1, ay + y + 1, {200, 30, 30});
  }
  cv.text(ax - 2 * s, ay + ah + 2 * s, "N", s, {0, 0, 0});
}

}  // namespace

void writeTopDownPng(const std::string& path, const Dem& dem, double ppm, const std::vector<MapLine>& lines,
                     const std::vector<MapMarker>& markers) {
  if (dem.cols <= 0 || dem.rows <= 0 || !(ppm > 0)) throw InvalidArgument("writeTopDownPng: empty height grid or bad scale");
  const double x0 = dem.origin_x, y1 = dem.origin_y;  // top-left
  Canvas cv{std::max(1, static_cast<int>(std::lround(dem.width() * ppm))), std::max(1, static_cast<int>(std::lround(dem.height() * ppm))), {}};
  cv.rgb.assign(std::size_t(cv.w) * cv.h * 3, 0);
  const double step = 1.0 / ppm;
  const double az = 315 * M_PI / 180, zen = 45 * M_PI / 180;
  for (int py = 0; py < cv.h; ++py)
    for (int px = 0; px < cv.w; ++px) {
      const double x = x0 + (px + 0.5) * step, y = y1 - (py + 0.5) * step;
      const double zx0 = dem.heightAt(x - step, y), zx1 = dem.heightAt(x + step, y);
      const double zy0 = dem.heightAt(x, y - step), zy1 = dem.heightAt(x, y + step);
      Rgb c{20, 30, 90};
      if (std::isfinite(zx0 + zx1 + zy0 + zy1)) {
        const double gx = (zx1 - zx0) / (2 * step), gy = (zy1 - zy0) / (2 * step);
        const double slope = std::atan(std::hypot(gx, gy)), aspect = std::atan2(-gx, -gy);  // downhill direction, from +y
        const double shade = std::cos(zen) * std::cos(slope) + std::sin(zen) * std::sin(slope) * std::cos(az - aspect - M_PI);
        const auto v = static_cast<std::uint8_t>(std::clamp(60 + 180 * shade, 0.0, 255.0));
        c = {v, static_cast<std::uint8_t>(v * 0.93), static_cast<std::uint8_t>(v * 0.85)};  // a Martian tint
      }
      for (int k = 0; k < 3; ++k) cv.rgb[(std::size_t(py) * cv.w + px) * 3 + k] = c[k];
    }
  auto toPx = [&](const Point& p) { return Eigen::Vector2d((p.x() - x0) * ppm, (y1 - p.y()) * ppm); };
  for (const MapLine& l : lines)
    for (std::size_t k = 0; k + 1 < l.points.size() || (k == 0 && l.points.size() == 1); ++k) {
      const Eigen::Vector2d a = toPx(l.points[k]), b = toPx(l.points[std::min(k + 1, l.points.size() - 1)]);
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() * 2)));
      for (int s = 0; s <= n; ++s) {
        const Eigen::Vector2d p = a + (b - a) * (double(s) / n);
        cv.disc(p.x(), p.y(), 0.5 * l.width_px, l.colour);
      }
    }
  for (const MapMarker& m : markers) {
    const Eigen::Vector2d p = toPx(m.at);
    cv.disc(p.x(), p.y(), m.radius_px + 1, {0, 0, 0});
    cv.disc(p.x(), p.y(), m.radius_px, m.colour);
  }
  const int s = std::max(1, cv.w / 520);
  for (const MapMarker& m : markers) {
    if (m.label.empty()) continue;
    const Eigen::Vector2d p = toPx(m.at);
    const int w = textWidth(m.label) * s;
    int x = static_cast<int>(p.x() + m.radius_px + 3 * s);
    if (x + w > cv.w - s) x = static_cast<int>(p.x() - m.radius_px - 3 * s) - w;  // left of it near the east edge
    cv.label(x, static_cast<int>(p.y() - 3.5 * s), m.label, s);
  }
  decorate(cv, ppm, lines, markers);
  const GdalApi& g = gdal();
  GDALDriverH mem = g.GDALGetDriverByName("MEM");
  GDALDriverH png = g.GDALGetDriverByName("PNG");
  if (!mem || !png) throw FileError(path, "GDAL lacks the MEM or PNG driver");
  GDALDatasetH ds = g.GDALCreate(mem, "", cv.w, cv.h, 3, GDT_Byte, nullptr);
  if (!ds) throw FileError(path, "cannot create an in-memory image");
  const CPLErr err =
      g.GDALDatasetRasterIO(ds, GF_Write, 0, 0, cv.w, cv.h, cv.rgb.data(), cv.w, cv.h, GDT_Byte, 3, nullptr, 3, 3 * cv.w, 1);
  const auto tmp = temporarySibling(path);
  GDALDatasetH out = err == CE_None ? g.GDALCreateCopy(png, tmp.c_str(), ds, FALSE, nullptr, nullptr, nullptr) : nullptr;
  g.GDALClose(ds);
  if (!out) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw FileError(path, "cannot write PNG");
  }
  g.GDALClose(out);
  std::error_code ec;
  std::filesystem::remove(tmp.string() + ".aux.xml", ec);
  commitTemporary(tmp, path);
}

}  // namespace itmnav::io
