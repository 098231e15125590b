// Strata's default path-class passes. They partition every light path: each path
// that reaches a lamp, an emissive surface or the world lands in exactly one of them
// (tests/cpp/lpe/lpe_automaton_test.cpp proves it on the compiled automaton), so
// they sum to Combined. Eye-first, as Heckbert writes them; x = [LB] any emitter or
// the world, D/G/S the scattering of the first vertex.
#pragma once

#include <array>
#include <string_view>

namespace strata {

struct PathPassDefinition {
  std::string_view name;
  std::string_view expression;
  std::string_view meaning;
};

inline constexpr std::array<PathPassDefinition, 7> kDefaultPathPasses{{
    {"Emission", "C L", "lamps and emissive surfaces seen directly"},
    {"Environment", "C B", "the world seen directly"},
    {"Diffuse Direct", "C D [LB]", "light arriving straight at a diffuse surface"},
    {"Diffuse Indirect", "C D .* D .* [LB]", "light bounced off another diffuse surface: colour bleeding"},
    {"Caustic", "C D [GS]+ [LB]", "light focused by mirrors, glass or gloss onto a diffuse surface"},
    {"Glossy Direct", "C [GS] [LB]", "highlights and sharp reflections of lamps and the world"},
    {"Glossy Indirect", "C [GS] .+ [LB]", "reflections and refractions of the rest of the scene"},
}};

}  // namespace strata
