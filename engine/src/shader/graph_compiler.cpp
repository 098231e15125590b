// The compiler's state (see shader/graph_compiler.h).
#include "graph_compiler.h"

#include <algorithm>

#include "strata/core/error.h"
#include "strata/shader/shader_globals.h"
#include "strata/shader/shader_vm.h"

namespace strata::shader {

namespace {

constexpr NodeFamilyCompiler kFamilies[] = {compile_input_node, compile_math_node, compile_color_node,
                                            compile_vector_node, compile_texture_node, compile_image_node};

bool is_scalar(SocketType t) { return t == SocketType::Float || t == SocketType::Int || t == SocketType::Bool; }

Vec3 socket_value(const ShaderSocketDesc& s) {
  return is_scalar(s.type) ? Vec3(s.value[0], 0, 0) : Vec3(s.value[0], s.value[1], s.value[2]);
}

bool moves_the_point(ShaderOp op) { return op == ShaderOp::BumpEnter || op == ShaderOp::BumpLeave; }

}  // namespace

GraphCompiler::GraphCompiler(const ShaderGraphDesc& graph, std::string material, std::size_t texture_count,
                             std::vector<std::string>& warnings)
    : graph_(graph), material_(std::move(material)), texture_count_(texture_count), warnings_(warnings) {}

const ShaderNodeDesc* GraphCompiler::node_at(int node) const {
  return node >= 0 && std::size_t(node) < graph_.nodes.size() ? &graph_.nodes[std::size_t(node)] : nullptr;
}

std::string GraphCompiler::where(int node) const {
  const ShaderNodeDesc* n = node_at(node);
  return "material '" + material_ + "', node '" + (n != nullptr ? n->name : std::string("?")) + "'";
}

void GraphCompiler::warn(int node, const std::string& message) {
  const std::string text = where(node) + ": " + message;
  if (warned_.insert(text).second) warnings_.push_back(text);
}

ShaderReg GraphCompiler::new_register(const Vec3& initial, bool constant) {
  if (program_.registers.size() >= kMaxShaderRegisters)
    throw Error("material '" + material_ + "': its node graph needs more than " +
                std::to_string(kMaxShaderRegisters) + " values; simplify it");
  program_.registers.push_back(initial);
  constant_.push_back(constant);
  return ShaderReg(program_.registers.size() - 1);
}

ShaderReg GraphCompiler::constant(const Vec3& v) { return new_register(v, true); }

std::uint32_t GraphCompiler::add_data(const std::vector<float>& values) {
  std::vector<float>& data = program_.data;
  // Equal arrays share one offset, so instructions over them merge.
  for (std::size_t at = 0; at + values.size() <= data.size() && !values.empty(); ++at)
    if (std::equal(values.begin(), values.end(), data.begin() + std::ptrdiff_t(at))) return std::uint32_t(at);
  const auto at = std::uint32_t(data.size());
  data.insert(data.end(), values.begin(), values.end());
  return at;
}

std::array<ShaderReg, kMaxInstructionOutputs> GraphCompiler::emit(ShaderInstruction ins, int outputs,
                                                                  bool reads_point) {
  bool all_constant = !reads_point && !moves_the_point(ins.op);
  std::vector<std::uint32_t> key{std::uint32_t(ins.op), ins.mode, ins.mode2, ins.data,
                                 std::uint32_t(reads_point ? context_ : -1)};
  for (ShaderReg r : ins.in) {
    key.push_back(r);
    if (r != kNoReg && !is_constant(r)) all_constant = false;
  }
  if (!moves_the_point(ins.op)) {
    if (auto it = merged_.find(key); it != merged_.end()) return it->second;
  }
  std::array<ShaderReg, kMaxInstructionOutputs> out;
  out.fill(kNoReg);
  for (int i = 0; i < outputs; ++i) out[std::size_t(i)] = new_register(Vec3(0.0f), all_constant);
  ins.out = out;
  if (all_constant) {
    ShaderGlobals none;
    run_instruction(ins, program_.data.data(), none, program_.registers.data());
  } else {
    program_.code.push_back(ins);
  }
  if (!moves_the_point(ins.op)) merged_[key] = out;
  return out;
}

ShaderReg GraphCompiler::convert(ShaderReg value, SocketType from, SocketType to) {
  if (from == to || (is_scalar(from) && is_scalar(to))) return value;
  ShaderInstruction ins;
  ins.in[0] = value;
  if (from == SocketType::Shader || to == SocketType::Shader) return constant(Vec3(0.0f));
  if (is_scalar(from)) {
    ins.op = ShaderOp::FloatToVector;
  } else if (is_scalar(to)) {
    ins.op = from == SocketType::Color ? ShaderOp::ColorToFloat : ShaderOp::VectorToFloat;
  } else {
    return value;  // colour and vector share their three values
  }
  return emit(ins, 1)[0];
}

ShaderReg GraphCompiler::input(int node, const std::string& id, SocketType type, Vec3 fallback) {
  const ShaderNodeDesc* n = node_at(node);
  const ShaderSocketDesc* s = n != nullptr ? n->input(id) : nullptr;
  if (s == nullptr) return constant(fallback);
  if (!s->linked()) return convert(constant(socket_value(*s)), s->type, type);
  const Value v = output(s->from_node, s->from_output);
  return convert(v.reg, v.type, type);
}

Value GraphCompiler::output(int node, const std::string& id) {
  const ShaderNodeDesc* n = node_at(node);
  if (n == nullptr) throw Error("material '" + material_ + "': a link comes from node " + std::to_string(node) +
                                ", which the graph does not have");
  const auto key = std::make_pair(node, context_);
  if (compiled_.find(key) == compiled_.end()) {
    if (compiling_.count(key) != 0) {
      warn(node, "the node graph is cyclic here; using the node's default output");
    } else {
      compiling_.insert(key);
      compile_node(node);
      compiling_.erase(key);
    }
  }
  const ShaderSocketDesc* socket = n->output(id);
  if (socket == nullptr) {
    warn(node, "a link comes from output '" + id + "', which the node does not have; using 0");
    return {constant(Vec3(0.0f)), SocketType::Float};
  }
  if (auto it = compiled_.find(key); it != compiled_.end()) {
    if (auto o = it->second.find(id); o != it->second.end()) return o->second;
  }
  return {constant(socket_value(*socket)), socket->type};
}

void GraphCompiler::compile_node(int node) {
  std::map<std::string, Value> outputs;
  NodeCompiler c(*this, node);
  c.bind_outputs(&outputs);
  bool known = false;
  for (NodeFamilyCompiler family : kFamilies)
    if ((known = family(c))) break;
  if (!known) warn(node, "node type " + c.node().type + " is not supported; using its default output");
  compiled_[std::make_pair(node, context_)] = std::move(outputs);
}

void GraphCompiler::remove_dead_code(const std::vector<ShaderReg>& roots) {
  std::vector<bool> live(program_.registers.size(), false);
  for (ShaderReg r : roots)
    if (r != kNoReg) live[r] = true;
  std::vector<ShaderInstruction>& code = program_.code;
  std::vector<bool> keep(code.size(), false);
  for (std::size_t i = code.size(); i-- > 0;) {
    const ShaderInstruction& ins = code[i];
    keep[i] = std::any_of(ins.out.begin(), ins.out.end(), [&](ShaderReg r) { return r != kNoReg && live[r]; });
    if (!keep[i]) continue;
    for (ShaderReg r : ins.in)
      if (r != kNoReg) live[r] = true;
  }
  std::vector<ShaderInstruction> kept;
  for (std::size_t i = 0; i < code.size(); ++i)
    if (keep[i]) kept.push_back(code[i]);
  code = std::move(kept);
}

void NodeCompiler::out(const std::string& id, ShaderReg r) {
  const ShaderSocketDesc* s = node().output(id);
  if (s != nullptr && outputs_ != nullptr) (*outputs_)[id] = Value{r, s->type};
}

std::uint8_t mode_of(NodeCompiler& c, const std::string& key, const std::vector<std::string>& names) {
  const std::string value = c.setting(key);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == value) return std::uint8_t(i);
  c.warn("setting " + key + " = '" + value + "' is not supported; using '" + names.front() + "'");
  return 0;
}

}  // namespace strata::shader
