// A path vertex made ready to shade: the BSDF as this point sees it (textured, blurred,
// seen from inside a dielectric, on a normal map's microsurface), the normals and
// frames its lobes shade around, and the view that next-event estimation, BSDF
// sampling and the pass split all evaluate.
#pragma once

#include <optional>

#include "strata/bsdf/bsdf.h"
#include "strata/bsdf/microfacet_normal_map.h"
#include "strata/bsdf/microfacet_walk.h"
#include "strata/core/deferred.h"
#include "strata/math/vec.h"
#include "strata/scene/program_shading.h"

namespace strata {

/// The objects a vertex may have to build, alive until the vertex is done. Deferred,
/// not std::optional: a Bsdf is ~1 KB, and zeroing the unused ones on every bounce
/// showed in profiles. Declare it default-initialised (`VertexStorage storage;`): a
/// value-initialised one (`{}`) would zero its storage after all.
struct VertexStorage {
  Deferred<ProgramShading> program;  ///< a shading program's closures at this point
  Deferred<Bsdf> textured;   ///< a textured, programmed or blurred material's BSDF at this point
  Deferred<Bsdf> exiting;    ///< the BSDF with eta inverted, leaving a dielectric
  Deferred<Bsdf> defensive;  ///< the facets see their BSDF from many viewers: a copy keeps the flag
  Deferred<MicrofacetNormalMap> facets;
  std::optional<WalkRandom> walk;
};

struct ShadingPoint {
  const Bsdf* bsdf;
  /// Microfacet normal mapping's microsurface, when it engages here (else null).
  const MicrofacetNormalMap* facets;
  /// Cycles' bump shadowing of diffuse lobes on a mapped normal.
  bool bump_shadowing;
  WalkRandom* walk;  ///< this vertex's random-walk numbers (random-walk lobes only; else null)
  /// Diffuse and dielectric lobes shade around n_diffuse, glossy and mirror reflections
  /// around n_glossy.
  Vec3 n_diffuse, n_glossy;
  BsdfView view;
  /// Shadow terminator remedies of the object (smooth meshes only; not on mapped normals).
  float terminator_cutoff, terminator_frequency;
};

}  // namespace strata
