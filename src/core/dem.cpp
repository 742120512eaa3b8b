#include "itmnav/core/dem.h"

#include <algorithm>
#include <limits>

namespace itmnav {

double Dem::heightAt(double x, double y) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (cols == 0 || rows == 0) return nan;
  if (x < origin_x || x > origin_x + width() || y > origin_y || y < origin_y - height()) return nan;
  const double fc = std::clamp((x - origin_x) / cell_x - 0.5, 0.0, cols - 1.0);
  const double fr = std::clamp((origin_y - y) / cell_y - 0.5, 0.0, rows - 1.0);
  const int c0 = std::min(static_cast<int>(fc), cols - 1), r0 = std::min(static_cast<int>(fr), rows - 1);
  const int c1 = std::min(c0 + 1, cols - 1), r1 = std::min(r0 + 1, rows - 1);
  const double tc = fc - c0, tr = fr - r0;
  const double top = at(r0, c0) * (1 - tc) + at(r0, c1) * tc;
  const double bottom = at(r1, c0) * (1 - tc) + at(r1, c1) * tc;
  return top * (1 - tr) + bottom * tr;
}

}  // namespace itmnav
