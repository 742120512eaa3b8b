// Internal: Embree's API, loaded when the first scene is built (a ray cast or a closest-point
// query), not when the program starts: libembree3 maps 44 MB and its loading costs about 1.3 ms
// of every command's start (measured: an empty program linked to it against one linked to TBB),
// which commands that never cast a ray (`itmnav mesh`, `plan`) paid. The inline helpers of its
// headers (rtcInitIntersectContext, rtcInitPointQueryContext) are used as they are.
#pragma once

#include <embree3/rtcore.h>

namespace itmnav::detail {

struct EmbreeApi {
#define ITMNAV_EMBREE_FUNCTION(name) decltype(&::name) name = nullptr;
#include "embree_functions.inc"
#undef ITMNAV_EMBREE_FUNCTION
};

/// Embree, loaded on first use. Thread safe. Throws itmnav::Error naming the library when it
/// cannot be loaded.
const EmbreeApi& embree();

}  // namespace itmnav::detail
