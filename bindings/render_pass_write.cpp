// Fast pixel write into Blender 3.x's RenderPass (see render_pass_write.h).
#include "render_pass_write.h"

#include <cstring>

#include "strata/render/session.h"

namespace strata::bindings {

bool write_render_pass(const Session& session, const std::string& name,
                       std::uintptr_t address, int width, int height, int channels) {
  if (address == 0) return false;
  const auto* pass = reinterpret_cast<const BlenderRenderPass*>(address);
  if (pass->channels != channels || pass->rectx != width || pass->recty != height) return false;
  // Blender keeps `name` NUL-terminated within its 64 bytes; anything else means the
  // address does not point at a RenderPass of the layout we know.
  const std::size_t len = strnlen(pass->name, sizeof(pass->name));
  if (len == sizeof(pass->name) || name != std::string_view(pass->name, len)) return false;
  if (pass->rect == nullptr) return false;
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                            static_cast<std::size_t>(channels);
  session.read_pass(name, pass->rect, count);
  return true;
}

}  // namespace strata::bindings
