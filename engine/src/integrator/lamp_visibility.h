// Which lamps a path's rays see, as Cycles decides it: by the lamp's ray visibility,
// its Multiple Importance switch, and on shadow catcher paths its Shadow Catcher mark.
#pragma once

#include "strata/light/light.h"
#include "strata/core/ray_visibility.h"

namespace strata {

/// Whether a BSDF ray of `kinds` (a camera ray: kRayCamera) may hit a lamp: Cycles'
/// lights_intersect and shade_light. After the camera only lamps with Multiple
/// Importance on are hit, since the others are only reached by next-event estimation.
inline bool hit_by(const Light& l, RayVisibility kinds) {
  return sees(l.visibility, kinds) && (kinds == kRayCamera || l.use_mis);
}

/// Whether a lamp lights a path: catcher paths see only the lamps marked Shadow Catcher.
inline bool lights_path(const Light& l, bool catcher_path) { return !catcher_path || l.is_shadow_catcher; }

}  // namespace strata
