// A top-down picture like the paper's Fig. 16h: the terrain hillshaded from a height grid,
// with polylines and markers drawn over it, written as PNG (through GDAL).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "itmnav/core/dem.h"

namespace itmnav::io {

using Rgb = std::array<std::uint8_t, 3>;

struct MapLine {
  std::vector<Point> points;  ///< world x, y (z ignored)
  Rgb colour{0, 0, 0};
  double width_px = 2;
  std::string legend;         ///< its entry in the legend (lines sharing a name share the entry); empty: none
};

struct MapMarker {
  Point at = Point::Zero();
  Rgb colour{0, 0, 0};
  double radius_px = 4;
  std::string legend;         ///< as MapLine::legend
  std::string label;          ///< written beside the marker (e.g. START, GOAL); empty: none
};

/// Hillshade (light from the north-west, 45 degrees up) of `heights` at `pixels_per_m`, lines
/// and markers on top, then a legend (top left, one entry per legend name), a scale bar
/// (bottom left, a round length near a fifth of the width) and a north arrow (top right; north
/// is +y, up in the picture). Missing heights are dark blue. Throws FileError when writing fails.
void writeTopDownPng(const std::string& path, const Dem& heights, double pixels_per_m, const std::vector<MapLine>& lines,
                     const std::vector<MapMarker>& markers = {});

}  // namespace itmnav::io
