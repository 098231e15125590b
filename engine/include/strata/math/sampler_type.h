// Which numbers a sample draws (math/sample_stream.h); a render setting
// (RenderSettings::sampler), kept with the sampler so that math/ needs nothing of render/.
#pragma once

namespace strata {

/// Owen-scrambled Sobol points, or independent PCG32 numbers (the baseline the bench
/// compares with).
enum class SamplerType { Sobol, Independent };

}  // namespace strata
