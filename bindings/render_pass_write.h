// The one place Strata reads a Blender struct through a raw address: the fast pixel
// write into a RenderPass of Blender 3.x. Assigning `pass.rect` from Python costs
// ~0.9 s per 1080p RGBA pass and `rect.foreach_set` corrupts memory in 3.4, so the
// add-on hands us `pass.as_pointer()` and we copy the pixels from C++.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace strata {
class Session;
}

namespace strata::bindings {

/// Blender's `RenderPass` as declared in source/blender/render/RE_pipeline.h of the
/// 3.x series (unchanged from 2.80 to 3.6). Blender 4.0 replaced `rect` by an ImBuf,
/// so the add-on calls the fast path only when `bpy.app.version` is 3.x; the header
/// checks in write_render_pass catch a mismatched layout before anything is written.
struct BlenderRenderPass {
  BlenderRenderPass* next;
  BlenderRenderPass* prev;
  int channels;
  char name[64];     // EXR_PASS_MAXNAME
  char chan_id[8];   // EXR_PASS_MAXCHAN
  float* rect;       // rectx * recty * channels floats, rows bottom-up
  int rectx, recty;
  char fullname[64]; // EXR_PASS_MAXNAME
  char view[64];     // EXR_VIEW_MAXNAME
  int view_id;
  int pad;
};
static_assert(offsetof(BlenderRenderPass, channels) == 16);
static_assert(offsetof(BlenderRenderPass, name) == 20);
static_assert(offsetof(BlenderRenderPass, chan_id) == 84);
static_assert(offsetof(BlenderRenderPass, rect) == 96);
static_assert(offsetof(BlenderRenderPass, rectx) == 104);
static_assert(offsetof(BlenderRenderPass, fullname) == 112);
static_assert(sizeof(BlenderRenderPass) == 248);

/// Copies the session's pass `name` into the RenderPass at `address` (GIL released
/// by the caller). Returns false, writing nothing, when the address is null or the
/// struct's `channels`, `rectx`, `recty`, `name` or `rect` disagree with what the
/// caller expects; the caller then falls back to the slow `pass.rect = array` path.
bool write_render_pass(const Session& session, const std::string& name,
                       std::uintptr_t address, int width, int height, int channels);

}  // namespace strata::bindings
