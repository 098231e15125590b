// The alphabet of light paths: one symbol per path vertex, as in OSL's light path
// expressions (event type x scattering type). Strata's event types: C camera (E in
// Heckbert's eye-first notation), R reflection, T transmission, L lamp, O emissive
// surface, B background (world). Scattering: D diffuse, G glossy, S singular (delta).
#pragma once

#include <cstdint>

namespace strata {

enum class Scatter : std::uint8_t { Diffuse = 0, Glossy = 1, Singular = 2 };

/// Symbols of the path alphabet. Scattering events are kReflectDiffuse + 3 * (T ? 1 : 0) + scatter.
enum PathSymbol : std::uint8_t {
  kSymbolCamera = 0,
  kSymbolLamp = 1,
  kSymbolObjectEmission = 2,
  kSymbolBackground = 3,
  kSymbolReflectDiffuse = 4,  // R D, R G, R S, T D, T G, T S follow
  kSymbolCount = 10,
};

constexpr PathSymbol scatter_symbol(bool transmission, Scatter s) {
  return PathSymbol(kSymbolReflectDiffuse + (transmission ? 3 : 0) + int(s));
}

/// A set of symbols, one bit each.
using SymbolSet = std::uint16_t;
inline constexpr SymbolSet kAllSymbols = (1u << kSymbolCount) - 1;

}  // namespace strata
