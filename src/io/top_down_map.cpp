#include "itmnav/io/top_down_map.h"

#include <gdal_priv.h>

#include <algorithm>
#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"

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
};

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
    cv.disc(p.x(), p.y(), m.radius_px, m.colour);
  }
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* png = GetGDALDriverManager()->GetDriverByName("PNG");
  if (!mem || !png) throw FileError(path, "GDAL lacks the MEM or PNG driver");
  GDALDataset* ds = mem->Create("", cv.w, cv.h, 3, GDT_Byte, nullptr);
  if (!ds) throw FileError(path, "cannot create an in-memory image");
  const CPLErr err = ds->RasterIO(GF_Write, 0, 0, cv.w, cv.h, cv.rgb.data(), cv.w, cv.h, GDT_Byte, 3, nullptr, 3, 3 * cv.w, 1);
  const auto tmp = temporarySibling(path);
  GDALDataset* out = err == CE_None ? png->CreateCopy(tmp.c_str(), ds, FALSE, nullptr, nullptr, nullptr) : nullptr;
  GDALClose(ds);
  if (!out) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw FileError(path, "cannot write PNG");
  }
  GDALClose(out);
  std::error_code ec;
  std::filesystem::remove(tmp.string() + ".aux.xml", ec);
  commitTemporary(tmp, path);
}

}  // namespace itmnav::io
