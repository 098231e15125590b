// The pixel filters Cycles offers (film/pixel_filter.h); a render setting
// (RenderSettings::filter), kept with the film so that the film needs nothing of render/.
#pragma once

namespace strata {

enum class FilterType { Box, Gaussian, BlackmanHarris };

}  // namespace strata
