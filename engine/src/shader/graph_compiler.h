// The compiler's state while it turns a graph into a program (shader/shader_compiler.h),
// and the view of it that each node family's compile function gets (NodeCompiler).
// Nodes are compiled on demand from the output backwards, so unreachable nodes never
// are; each node once per Bump context.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "strata/shader/shader_graph.h"
#include "strata/shader/shader_program.h"

namespace strata::shader {

/// A register and the socket type its value has.
struct Value {
  ShaderReg reg = kNoReg;
  SocketType type = SocketType::Float;
};

class GraphCompiler {
 public:
  GraphCompiler(const ShaderGraphDesc& graph, std::string material, std::size_t texture_count,
                std::vector<std::string>& warnings);

  const ShaderGraphDesc& graph() const { return graph_; }
  ShaderProgram& program() { return program_; }
  std::size_t texture_count() const { return texture_count_; }

  /// The value of input `id` of node `node`, converted to `type` as Blender converts
  /// sockets (compiles what drives it). An input the node lacks gives `fallback`.
  ShaderReg input(int node, const std::string& id, SocketType type, Vec3 fallback = Vec3(0.0f));
  /// The value an output of a node has (compiles the node).
  Value output(int node, const std::string& id);
  /// A register holding a constant.
  ShaderReg constant(const Vec3& v);
  ShaderReg constant(float f) { return constant(Vec3(f, 0, 0)); }
  bool is_constant(ShaderReg r) const { return r < constant_.size() && constant_[r]; }
  Vec3 value_of(ShaderReg r) const { return program_.registers[r]; }
  /// `value` converted from type `from` to `to`.
  ShaderReg convert(ShaderReg value, SocketType from, SocketType to);

  /// Appends `ins` with `outputs` fresh output registers and returns them. It is folded
  /// (run now, its outputs constants) when every input is constant and it reads
  /// nothing of the point; merged with an equal earlier instruction when there is one.
  std::array<ShaderReg, kMaxInstructionOutputs> emit(ShaderInstruction ins, int outputs, bool reads_point = false);
  /// Stores floats in the program's data; returns their offset.
  std::uint32_t add_data(const std::vector<float>& values);

  void warn(int node, const std::string& message);
  std::string where(int node) const;
  const std::string& material() const { return material_; }

  /// Bump: nodes compiled while a context other than 0 is active are separate copies
  /// that see the point moved by a pixel's dx or dy.
  int bump_context() const { return context_; }
  void set_bump_context(int context) { context_ = context; }

  /// Removes instructions whose outputs nothing reads; renumbers nothing.
  void remove_dead_code(const std::vector<ShaderReg>& roots);

 private:
  ShaderReg new_register(const Vec3& initial, bool constant);
  void compile_node(int node);
  const ShaderNodeDesc* node_at(int node) const;

  const ShaderGraphDesc& graph_;
  std::string material_;
  std::size_t texture_count_;
  std::vector<std::string>& warnings_;
  ShaderProgram program_;
  std::vector<bool> constant_;
  std::map<std::pair<int, int>, std::map<std::string, Value>> compiled_;  // (node, context) -> outputs
  std::set<std::pair<int, int>> compiling_;                                // cycle detection
  std::map<std::vector<std::uint32_t>, std::array<ShaderReg, kMaxInstructionOutputs>> merged_;
  std::set<std::string> warned_;
  int context_ = 0;
};

/// What a node family's compile function sees of the node it compiles.
class NodeCompiler {
 public:
  NodeCompiler(GraphCompiler& c, int node) : c_(c), node_(node) {}
  const ShaderNodeDesc& node() const { return c_.graph().nodes[std::size_t(node_)]; }
  int index() const { return node_; }
  GraphCompiler& compiler() { return c_; }
  ShaderReg in(const std::string& id, SocketType type, Vec3 fallback = Vec3(0.0f)) {
    return c_.input(node_, id, type, fallback);
  }
  ShaderReg in_float(const std::string& id, float fallback = 0) { return in(id, SocketType::Float, Vec3(fallback)); }
  ShaderReg in_vector(const std::string& id) { return in(id, SocketType::Vector); }
  ShaderReg in_color(const std::string& id) { return in(id, SocketType::Color); }
  /// Whether any node of the graph reads this node's output `id` (Cycles computes some
  /// outputs only then, and an image's alpha association depends on it).
  bool output_read(const std::string& id) const {
    for (const ShaderNodeDesc& n : c_.graph().nodes)
      for (const ShaderSocketDesc& s : n.inputs)
        if (s.from_node == node_ && s.from_output == id) return true;
    return false;
  }
  bool linked(const std::string& id) const {
    const ShaderSocketDesc* s = node().input(id);
    return s != nullptr && s->linked();
  }
  /// Sets the node's output `id` (its type is the output socket's).
  void out(const std::string& id, ShaderReg r);
  std::array<ShaderReg, kMaxInstructionOutputs> emit(const ShaderInstruction& ins, int outputs,
                                                     bool reads_point = false) {
    return c_.emit(ins, outputs, reads_point);
  }
  void warn(const std::string& message) { c_.warn(node_, message); }
  std::string setting(const std::string& key, const std::string& fallback = "") const {
    return node().string(key, fallback);
  }
  double number(const std::string& key, double fallback = 0) const { return node().number(key, fallback); }
  ShaderNeeds& needs() { return c_.program().needs; }
  std::map<std::string, Value>& outputs() { return *outputs_; }
  void bind_outputs(std::map<std::string, Value>* outputs) { outputs_ = outputs; }

 private:
  GraphCompiler& c_;
  int node_;
  std::map<std::string, Value>* outputs_ = nullptr;
};

/// A node family's compile function: false when the node is not of its family.
using NodeFamilyCompiler = bool (*)(NodeCompiler&);

/// The families, tried in turn (shader/nodes/*.cpp each define one).
bool compile_input_node(NodeCompiler& c);
bool compile_math_node(NodeCompiler& c);
bool compile_color_node(NodeCompiler& c);
bool compile_vector_node(NodeCompiler& c);
bool compile_texture_node(NodeCompiler& c);
bool compile_image_node(NodeCompiler& c);

/// A Mode setting by name: `names[i]` has mode i; unknown names warn and give 0.
std::uint8_t mode_of(NodeCompiler& c, const std::string& key, const std::vector<std::string>& names);

}  // namespace strata::shader
