// A DEM as a triangle mesh: one vertex per cell centre, each square of four centres split in
// two along the diagonal that fits the heights better; squares with a missing corner are
// left out. The global map of paper §6 becomes an ITM this way.
#pragma once

#include "itmnav/core/dem.h"
#include "itmnav/core/types.h"

namespace itmnav::terrain {

TriangleMesh demToMesh(const Dem& dem);

}  // namespace itmnav::terrain
