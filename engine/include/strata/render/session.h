// A render session: validates and commits a scene description, renders it on TBB
// worker threads in the background, and hands out progress and pass pixels.
// Thread-safe: progress(), cancel() and read_pass() may be called from any thread
// while the render runs (the add-on polls them from Blender's Python thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "strata/settings/render_settings.h"
#include "strata/scene/mesh_repair.h"
#include "strata/scene/scene_desc.h"

namespace strata {

struct Progress {
  std::uint32_t samples_done = 0;   ///< samples every pixel of the region has
  std::uint32_t samples_total = 0;
  double fraction_done = 0;         ///< of all pixel samples, for a progress bar
  double elapsed_seconds = 0;       ///< since start()
  std::uint64_t rays_traced = 0;    ///< camera, bounce and shadow rays
  std::size_t memory_bytes = 0;     ///< the engine's own accounting: scene, BVH, film
  /// The most the engine held at once: while the session is built, the SceneDesc it
  /// was given, the scene with the BVH at its build peak, and the film.
  std::size_t peak_memory_bytes = 0;
  /// Of memory_bytes, the ray-query structures: Embree's BVHs, triangle clusters and
  /// flattened meshes' world positions.
  std::size_t bvh_memory_bytes = 0;
  /// Remaining relMSE of Combined estimated from the halves of each pixel's
  /// power-of-two prefix (Film::estimate_relmse; no reference needed); updated after
  /// rounds; NaN until two samples exist.
  double relmse_estimate = 0;
  bool finished = false;            ///< done, cancelled or stopped by the time limit
  bool cancelled = false;
};

class Session {
 public:
  /// Validates and commits the scene (builds the BVH). Throws strata::Error naming
  /// the object and the problem when the scene cannot be rendered.
  Session(const SceneDesc& scene, const RenderSettings& settings, const FilmDesc& film);
  ~Session();  ///< cancels and joins a running render
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  void start();   ///< starts rendering in the background; returns at once
  void cancel();  ///< asks the render to stop; returns at once
  /// Waits up to `timeout_seconds` for the render to finish. Returns true once it has
  /// finished; rethrows (as strata::Error) an error raised on a render thread.
  bool wait(double timeout_seconds);
  Progress progress() const;
  /// Problems that did not stop the render (e.g. degenerate triangles skipped).
  std::vector<std::string> warnings() const;
  /// Meshes the commit repaired (triangles dropped, normals replaced), by mesh index;
  /// the caller names the objects that use them.
  std::vector<MeshDefects> mesh_defects() const;

  /// The path tracer variant this render runs, by its bits' names
  /// (integrator/kernel_variant.h): "none" is the leanest.
  std::string kernel() const;

  /// Names of the passes this session accumulates ("Combined" first).
  std::vector<std::string> pass_names() const;
  int pass_channels(const std::string& name) const;  ///< throws for an unknown pass
  /// Copies a pass, normalized by each pixel's sample count, into `dst`: rows of the
  /// region bottom-up, channels interleaved; `float_count` must equal
  /// width * height * channels. Safe while rendering (gives the current state).
  void read_pass(const std::string& name, float* dst, std::size_t float_count) const;

  const FilmDesc& film() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
