// How next-event estimation picks an emitter (light/light_sampler.h); a render setting
// (RenderSettings::light_sampling), kept with the light sampler so that it needs
// nothing of render/.
#pragma once

namespace strata {

/// By a light tree that weighs distance and orientation from the shading point, or by
/// power alone.
enum class LightSampling { Tree, Power };

}  // namespace strata
