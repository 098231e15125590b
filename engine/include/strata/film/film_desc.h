// FilmDesc: the image size and the rendered region inside the full frame.
#pragma once

namespace strata {

/// The image: the full frame (after resolution percentage) and the rendered region
/// inside it, in pixels from the lower-left corner (Blender's rows go bottom-up).
struct FilmDesc {
  int full_width = 64, full_height = 64;
  int x0 = 0, y0 = 0;           ///< region origin in the full frame
  int width = 64, height = 64;  ///< region size
};

}  // namespace strata
