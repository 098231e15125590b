// Lookups in a node's description (see shader/shader_graph.h).
#include "strata/shader/shader_graph.h"

namespace strata {

namespace {

const ShaderSocketDesc* find(const std::vector<ShaderSocketDesc>& sockets, const std::string& id) {
  for (const ShaderSocketDesc& s : sockets)
    if (s.id == id) return &s;
  return nullptr;
}

}  // namespace

const ShaderSocketDesc* ShaderNodeDesc::input(const std::string& id) const { return find(inputs, id); }
const ShaderSocketDesc* ShaderNodeDesc::output(const std::string& id) const { return find(outputs, id); }

std::string ShaderNodeDesc::string(const std::string& key, const std::string& fallback) const {
  auto it = strings.find(key);
  return it != strings.end() ? it->second : fallback;
}

double ShaderNodeDesc::number(const std::string& key, double fallback) const {
  auto it = numbers.find(key);
  return it != numbers.end() ? it->second : fallback;
}

}  // namespace strata
