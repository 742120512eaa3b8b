// A 5 x 7 pixel font for the labels of the top-down map (legend, scale bar, north arrow,
// start and goal): capitals, digits and a few signs; lower case is drawn as capitals.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace itmnav::io {

/// Rows top to bottom, bit 4 the leftmost column. A character without a glyph draws as a box.
const std::array<std::uint8_t, 7>& glyph(char c);
/// Width in font pixels of `text` (5 per character plus 1 between).
int textWidth(const std::string& text);

}  // namespace itmnav::io
