// The film's pass layout (see render/pass_layout.h).
#include "render/pass_layout.h"

#include <algorithm>
#include <array>
#include <exception>
#include <new>
#include <optional>
#include <string>

#include "strata/core/error.h"
#include "strata/integrator/path_tracer.h"
#include "strata/lpe/lpe_error.h"

namespace strata {

namespace {

/// The Color pass a Cycles-compatible Direct/Indirect pass is divided by, if any.
std::optional<PassType> color_of(PassType t) {
  switch (t) {
    case PassType::DiffuseDirect: case PassType::DiffuseIndirect: return PassType::DiffuseColor;
    case PassType::GlossyDirect: case PassType::GlossyIndirect: return PassType::GlossyColor;
    case PassType::TransmissionDirect: case PassType::TransmissionIndirect: return PassType::TransmissionColor;
    default: return std::nullopt;
  }
}

/// The film's own accumulators for a scene with a shadow catcher (film/shadow_catcher.h).
constexpr std::array<PassType, 4> kCatcherAccumulators{PassType::CatcherMatte, PassType::CatcherLight,
                                                       PassType::CatcherSamples, PassType::CatcherBackdrop};

/// The requested passes, then hidden Color accumulators that requested Direct /
/// Indirect passes divide by when their Color pass itself was not requested, then the
/// shadow catcher's accumulators when the scene has a catcher.
std::vector<PassRequest> expand_passes(const RenderSettings& s, bool has_shadow_catcher) {
  std::vector<PassRequest> all = s.passes;
  if (has_shadow_catcher)
    for (const PassType t : kCatcherAccumulators) all.push_back({"__Catcher" + std::to_string(int(t)), t, ""});
  for (const PassRequest& p : s.passes) {
    const auto color = color_of(p.type);
    if (!color) continue;
    const bool present = std::any_of(all.begin(), all.end(), [&](const PassRequest& q) { return q.type == *color; });
    if (!present) all.push_back({"__" + std::string(blender_pass_name(*color)), *color, ""});
  }
  return all;
}

}  // namespace

std::vector<PassSpec> film_passes(const RenderSettings& s, bool has_shadow_catcher) {
  const std::vector<PassRequest> all = expand_passes(s, has_shadow_catcher);
  std::vector<PassSpec> passes{{"Combined", 4}};
  for (std::size_t k = 0; k < all.size(); ++k) {
    const PassRequest& p = all[k];
    if (p.name.empty()) throw Error("passes: a pass needs a name");
    if (k < s.passes.size() && p.name.starts_with("__"))
      throw Error("pass '" + p.name + "': names starting with '__' are reserved for Strata's own accumulators");
    for (const PassSpec& q : passes)
      if (q.name == p.name) throw Error("pass '" + p.name + "': the name is used twice");
    PassSpec spec{p.name, pass_channels(p.type), pass_is_first_sample_only(p.type)};
    spec.hidden = k >= s.passes.size();
    if (const auto color = color_of(p.type))
      for (std::size_t j = 0; j < all.size(); ++j)
        if (all[j].type == *color) spec.divide_by = int(j) + 1;  // film index: Combined is 0
    passes.push_back(spec);
  }
  return passes;
}

/// The automaton of the path-class passes, rule i = the i-th PathClass request.
std::unique_ptr<LpeAutomaton> compile_path_passes(const RenderSettings& s) {
  std::vector<std::string> expressions;
  for (const PassRequest& p : s.passes) {
    if (p.type != PassType::PathClass) continue;
    try {
      LpeAutomaton({p.expression});  // compiled alone first, so an error names its pass
    } catch (const std::bad_alloc&) {
      throw Error("pass '" + p.name + "': its light path expression needs more memory than there is; simplify it");
    } catch (const std::exception& e) {  // a syntax error, or beyond the automaton's limits
      throw Error("pass '" + p.name + "': " + e.what());
    }
    expressions.push_back(p.expression);
  }
  if (expressions.empty()) return nullptr;
  if (expressions.size() > LpeAutomaton::kMaxRules)
    throw Error("passes: at most " + std::to_string(LpeAutomaton::kMaxRules) + " path-class passes per render");
  try {
    return std::make_unique<LpeAutomaton>(expressions);
  } catch (const std::bad_alloc&) {
    throw Error("passes: the path-class passes' expressions together need more memory than there is");
  } catch (const LpeError& e) {  // each compiled alone above: only the limits of the whole remain
    throw Error(std::string("passes: ") + e.what());
  }
}

std::vector<PassSource> pass_sources(const RenderSettings& s, bool has_shadow_catcher) {
  std::vector<PassSource> out;
  int rule = 0;
  for (const PassRequest& p : expand_passes(s, has_shadow_catcher)) {
    int index = 0;
    switch (p.type) {
      case PassType::PathClass: index = rule++; break;
      case PassType::DiffuseDirect: index = kDiffuseDirect; break;
      case PassType::DiffuseIndirect: index = kDiffuseIndirect; break;
      case PassType::GlossyDirect: index = kGlossyDirect; break;
      case PassType::GlossyIndirect: index = kGlossyIndirect; break;
      case PassType::TransmissionDirect: index = kTransmissionDirect; break;
      case PassType::TransmissionIndirect: index = kTransmissionIndirect; break;
      case PassType::Emission: index = kEmit; break;
      case PassType::Environment: index = kEnvironment; break;
      default: break;
    }
    out.push_back({p.type, index});
  }
  return out;
}

bool is_cycles_light_pass(PassType t) {
  switch (t) {
    case PassType::DiffuseDirect: case PassType::DiffuseIndirect: case PassType::GlossyDirect:
    case PassType::GlossyIndirect: case PassType::TransmissionDirect: case PassType::TransmissionIndirect:
    case PassType::Emission: case PassType::Environment:
      return true;
    default:
      return false;
  }
}

FirstHitNeeds FirstHitNeeds::of(const std::vector<PassSource>& sources) {
  FirstHitNeeds n;
  for (const PassSource& src : sources) switch (src.type) {
      case PassType::DiffuseColor: case PassType::GlossyColor: case PassType::TransmissionColor:
      case PassType::DenoisingAlbedo:
        n.colors = true;
        break;
      case PassType::Normal: case PassType::DenoisingNormal: n.normal = true; break;
      case PassType::UV: n.uv = true; break;
      case PassType::Depth: case PassType::ObjectIndex: case PassType::MaterialIndex: n.single = true; break;
      // No default: a new pass type must say here whether it reads the first hit.
      case PassType::PathClass: case PassType::DiffuseDirect: case PassType::DiffuseIndirect:
      case PassType::GlossyDirect: case PassType::GlossyIndirect: case PassType::TransmissionDirect:
      case PassType::TransmissionIndirect: case PassType::Emission: case PassType::Environment:
      case PassType::ShadowCatcher: case PassType::CatcherMatte: case PassType::CatcherLight:
      case PassType::CatcherSamples: case PassType::CatcherBackdrop:
        break;
    }
  return n;
}

}  // namespace strata
