// Shadow catcher passes composed when read (see render/composed_passes.h).
#include "render/composed_passes.h"

#include <algorithm>
#include <string>

#include "strata/core/error.h"
#include "strata/lpe/path_event.h"

namespace strata {

int ComposedPasses::film_index_of(PassType type) const {
  for (std::size_t k = 0; k < sources_.size(); ++k)
    if (sources_[k].type == type) return int(k) + 1;
  return -1;
}

bool ComposedPasses::sees_backdrop(int index) const {
  const PassSource& src = sources_[std::size_t(index - 1)];
  if (src.type != PassType::PathClass || !classifier_) return false;
  const RuleMask m = classifier_->accepted(classifier_->advance(classifier_->start(), kSymbolBackground));
  return (m >> src.index) & 1u;
}

bool ComposedPasses::composed(int index) const {
  const bool catcher_pass = index > 0 && sources_[std::size_t(index - 1)].type == PassType::ShadowCatcher;
  if (!has_shadow_catcher_) return catcher_pass;
  return index == 0 || catcher_pass || (catcher_combined_ == CatcherCombined::OverBackdrop && sees_backdrop(index));
}

std::vector<float> ComposedPasses::read_all(int index) const {
  const std::size_t pixels = std::size_t(film_.width()) * film_.height();
  std::vector<float> v(pixels * std::size_t(film_.passes()[std::size_t(index)].channels));
  film_.read(index, v.data(), v.size());
  return v;
}

void ComposedPasses::read(int index, float* dst, std::size_t float_count) const {
  const std::size_t pixels = std::size_t(film_.width()) * film_.height();
  const int channels = film_.passes()[std::size_t(index)].channels;
  if (float_count != pixels * std::size_t(channels))
    throw Error("film: pass '" + film_.passes()[std::size_t(index)].name + "' needs " +
                std::to_string(pixels * std::size_t(channels)) + " floats, the destination holds " +
                std::to_string(float_count));
  if (!has_shadow_catcher_) {  // the Shadow Catcher pass without catchers: no shadow
    std::fill_n(dst, float_count, 1.0f);
    return;
  }
  const std::vector<float> combined = read_all(0), matte = read_all(film_index_of(PassType::CatcherMatte)),
                           light = read_all(film_index_of(PassType::CatcherLight)),
                           caught = read_all(film_index_of(PassType::CatcherSamples)),
                           backdrop = read_all(film_index_of(PassType::CatcherBackdrop));
  const std::vector<float> own = index == 0 ? std::vector<float>{} : read_all(index);
  const auto rgb = [](const std::vector<float>& v, std::size_t i, int stride) {
    return Rgb(v[i * stride], v[i * stride + 1], v[i * stride + 2]);
  };
  for (std::size_t i = 0; i < pixels; ++i) {
    const CatcherPixel p{rgb(combined, i, 4), combined[4 * i + 3], rgb(matte, i, 4), matte[4 * i + 3],
                         rgb(light, i, 3),    caught[i],           rgb(backdrop, i, 3)};
    float* out = dst + i * std::size_t(channels);
    if (index == 0) {
      const CatcherComposite c = composite_combined(p, catcher_combined_);
      out[0] = c.rgb.x, out[1] = c.rgb.y, out[2] = c.rgb.z, out[3] = c.alpha;
    } else if (sources_[std::size_t(index - 1)].type == PassType::ShadowCatcher) {
      const Rgb f = shadow_catcher_factor(p);
      out[0] = f.x, out[1] = f.y, out[2] = f.z;
    } else {  // a path class with the world seen directly: the world behind the catcher too
      const Rgb behind = composite_combined(p, catcher_combined_).backdrop_added;
      for (int c = 0; c < 3; ++c) out[c] = own[i * 3 + std::size_t(c)] + behind[c];
    }
  }
}

}  // namespace strata
