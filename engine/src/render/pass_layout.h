// Which passes a render's film holds and where each takes its per-sample value from:
// the requested passes, then the hidden accumulators they need (the Color passes that
// Direct and Indirect divide by, the shadow catcher's), the path-class passes'
// automaton, and which of the camera ray's first-hit values the data passes read.
// The session builds these once per render; the kernel variant follows from them.
#pragma once

#include <memory>
#include <vector>

#include "strata/film/film.h"
#include "strata/lpe/lpe_automaton.h"
#include "strata/settings/passes.h"
#include "strata/settings/render_settings.h"

namespace strata {

/// The film's passes: Combined, the requested ones, then the hidden accumulators
/// they need. Throws for a pass without a name, a name used twice, or a requested
/// name starting with "__" (kept for the accumulators).
std::vector<PassSpec> film_passes(const RenderSettings& s, bool has_shadow_catcher);

/// The automaton of the path-class passes, rule i = the i-th PathClass request; null
/// when none is requested. Throws naming the pass whose expression does not compile.
std::unique_ptr<LpeAutomaton> compile_path_passes(const RenderSettings& s);

/// Where a film pass (after Combined) takes its per-sample value from.
struct PassSource {
  PassType type;
  int index;  ///< PathClass: rule; Cycles light passes: CyclesLight entry
};

/// Film pass k + 1 (after Combined) takes its value from element k.
std::vector<PassSource> pass_sources(const RenderSettings& s, bool has_shadow_catcher);

/// Cycles' Direct, Indirect, Emit and Env passes: the kernel splits light for them.
bool is_cycles_light_pass(PassType t);

/// Which of the camera ray's first-hit values the requested passes read.
struct FirstHitNeeds {
  bool colors = false;  ///< Diffuse / Glossy / Transmission Color, Denoising Albedo
  bool normal = false;  ///< Normal, Denoising Normal
  bool uv = false;
  bool single = false;  ///< Depth, Object / Material Index: sample 0's value
  bool any() const { return colors || normal || uv || single; }

  static FirstHitNeeds of(const std::vector<PassSource>& sources);
};

}  // namespace strata
