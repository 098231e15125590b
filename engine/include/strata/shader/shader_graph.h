// A shader node graph as the add-on exports it: Blender's nodes with their settings,
// unlinked input values and links, after groups were flattened and reroutes and muted
// nodes resolved. It says only what Blender has; what the nodes compute is the
// compiler's business (shader/shader_compiler.h).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace strata {

/// Blender's socket types, as far as shading programs distinguish them.
enum class SocketType : std::uint8_t { Float, Int, Bool, Vector, Color, Shader };

/// One input or output socket. `id` is Blender's socket identifier ("Value_001",
/// "A_Color"), unique within the node where names are not.
struct ShaderSocketDesc {
  std::string id;
  SocketType type = SocketType::Float;
  /// An unlinked input's value: x for a float, xyz for a vector, rgba for a colour.
  std::array<float, 4> value{0, 0, 0, 0};
  /// A linked input: the node it comes from (index into ShaderGraphDesc::nodes) and
  /// that node's output identifier; -1: unlinked.
  std::int32_t from_node = -1;
  std::string from_output;
  bool linked() const { return from_node >= 0; }
};

struct ShaderNodeDesc {
  std::string type;  ///< Blender's bl_idname, e.g. "ShaderNodeMath"
  std::string name;  ///< for messages, with the groups it sits in ("Group > Noise Texture")
  /// Enum and string properties (operation, blend_type, data_type, uv_map, ...).
  std::map<std::string, std::string> strings;
  /// Numeric and boolean properties (use_clamp, ...).
  std::map<std::string, double> numbers;
  /// Array data: a Color Ramp's stops (position r g b a each), a curve's points.
  std::map<std::string, std::vector<float>> arrays;
  std::vector<ShaderSocketDesc> inputs;
  std::vector<ShaderSocketDesc> outputs;  ///< identifiers and types only

  const ShaderSocketDesc* input(const std::string& id) const;
  const ShaderSocketDesc* output(const std::string& id) const;
  std::string string(const std::string& key, const std::string& fallback = "") const;
  double number(const std::string& key, double fallback = 0) const;
};

/// A node tree: its nodes and the output node a program starts from (the active
/// Material Output; later the World Output and Light Output).
struct ShaderGraphDesc {
  std::vector<ShaderNodeDesc> nodes;
  std::int32_t output = -1;
};

}  // namespace strata
