// Pass names and channel counts (see settings/passes.h).
#include "strata/settings/passes.h"

#include <array>
#include <utility>

namespace strata {

namespace {

constexpr std::array<std::pair<PassType, std::string_view>, 19> kBlenderNames{{
    {PassType::DiffuseDirect, "DiffDir"},
    {PassType::DiffuseIndirect, "DiffInd"},
    {PassType::DiffuseColor, "DiffCol"},
    {PassType::GlossyDirect, "GlossDir"},
    {PassType::GlossyIndirect, "GlossInd"},
    {PassType::GlossyColor, "GlossCol"},
    {PassType::TransmissionDirect, "TransDir"},
    {PassType::TransmissionIndirect, "TransInd"},
    {PassType::TransmissionColor, "TransCol"},
    {PassType::Emission, "Emit"},
    {PassType::Environment, "Env"},
    {PassType::Depth, "Depth"},
    {PassType::Normal, "Normal"},
    {PassType::UV, "UV"},
    {PassType::ObjectIndex, "IndexOB"},
    {PassType::MaterialIndex, "IndexMA"},
    {PassType::DenoisingAlbedo, "Denoising Albedo"},
    {PassType::DenoisingNormal, "Denoising Normal"},
    {PassType::ShadowCatcher, "Shadow Catcher"},
}};

}  // namespace

int pass_channels(PassType type) {
  switch (type) {
    case PassType::Depth:
    case PassType::ObjectIndex:
    case PassType::MaterialIndex:
    case PassType::CatcherSamples:
      return 1;
    case PassType::CatcherMatte:
      return 4;
    default:
      return 3;
  }
}

bool pass_is_first_sample_only(PassType type) {
  return type == PassType::Depth || type == PassType::ObjectIndex || type == PassType::MaterialIndex;
}

std::string_view blender_pass_name(PassType type) {
  for (const auto& [t, name] : kBlenderNames)
    if (t == type) return name;
  return {};
}

std::optional<PassType> pass_type_from_blender_name(std::string_view name) {
  for (const auto& [t, n] : kBlenderNames)
    if (n == name) return t;
  return std::nullopt;
}

}  // namespace strata
