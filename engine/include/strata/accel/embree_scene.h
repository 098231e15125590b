// The ray-query back end: Embree BVHs built with RTC_SCENE_FLAG_ROBUST. A mesh that
// several objects share has one BVH of its own, instanced into the top-level scene
// (two-level traversal); a mesh given in world space (one object's, flattened by the
// caller) goes straight into the top-level BVH, as Cycles builds one BVH over the
// meshes it does not instance (one-level traversal). Watertight queries make triangles
// Embree user geometry: clusters of up to four neighbouring triangles, tested by
// Strata's watertight test (math/watertight_triangle.h), in boxes padded past the
// rounding of Embree's box test, so no ray slips between triangles, not even through a
// shared vertex. The only file that knows Embree.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "strata/math/ray.h"
#include "strata/math/transform.h"
#include "strata/core/ray_visibility.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace strata {

struct Hit {
  float t = 0;
  float u = 0, v = 0;  ///< barycentrics of vertices 1 and 2
  std::uint32_t instance = 0, primitive = 0;
};

/// The geometry of one mesh as Embree reads it (buffers stay owned by the caller and
/// must outlive the EmbreeScene; `positions` must have one padding element at the end).
struct EmbreeMeshInput {
  const Vec3* positions;
  std::size_t vertex_count;
  const std::array<std::uint32_t, 3>* triangles;
  std::size_t triangle_count;
};

struct ClusteredMesh;

/// Which ray/triangle test the queries use: Strata's watertight one (no ray slips
/// between triangles; Embree user geometry) or Embree's own robust one (faster: it
/// lives in Embree's SIMD leaves and spatial-split BVH, but loses some of the rays
/// aimed exactly at a vertex).
enum class TriangleTest { Watertight, Embree };

class EmbreeScene {
 public:
  /// `threads` limits Embree's own build threads (0: all).
  EmbreeScene(int threads, TriangleTest test);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Meshes get ids 0, 1, ... in order; a mesh's BVH is built only if an instance uses it.
  void add_mesh(const EmbreeMeshInput& mesh);
  /// Objects get ids 0, 1, ... in the order of add_instance and add_world_mesh calls
  /// (= Hit::instance). An instance traces `mesh` through `to_world` (two-level);
  /// a world mesh is traced as given, in the top-level BVH (its buffers, like those of
  /// add_mesh, stay owned by the caller).
  /// `mask`: the rays that see the object (core/ray_visibility.h object_mask).
  void add_instance(std::uint32_t mesh, const Affine& to_world, unsigned mask = kVisibleToAllRays);
  void add_world_mesh(const EmbreeMeshInput& mesh, unsigned mask = kVisibleToAllRays);
  void commit();  ///< builds every BVH; throws strata::Error on an Embree error

  /// The largest |coordinate| of a ray origin (RenderScene sets it from the extent of
  /// the scene and the camera). A ray beyond it, or with a non-finite origin, direction
  /// or interval, is never handed to Embree (whose assertions abort the process on it):
  /// it hits nothing.
  void set_ray_reach(float reach) { ray_reach_ = std::min(reach, kMaxRayReach); }
  float ray_reach() const { return ray_reach_; }
  /// Whether every ray within `ray_reach` stays in Embree's range once moved into the
  /// space of an instance placed by `to_world`: false for a singular or nearly singular
  /// transform (an object scaled to zero), whose mesh must be added in world space.
  static bool can_instance(const Affine& to_world, float ray_reach);

  /// The closest hit among the objects a ray of mask `mask` sees (ray_mask).
  bool intersect(const Ray& ray, Hit& hit, unsigned mask = kRayCamera) const;
  /// Whether an object that casts shadows (on a ray of mask `mask`) lies on the ray.
  bool occluded(const Ray& ray, unsigned mask = kRayShadow) const;
  /// Embree's memory and the triangle clusters.
  std::size_t memory_bytes() const { return std::size_t(std::max<long long>(0, memory_.load())); }
  /// The most Embree held at once, build temporaries included.
  std::size_t peak_memory_bytes() const { return std::size_t(std::max<long long>(0, peak_.load())); }

 private:
  /// An object of the top-level scene: its triangle clusters (none with Embree's
  /// triangles) and where they are placed (identity for a world mesh).
  struct Placement {
    ClusteredMesh* clusters;
    Affine to_world;
  };

  /// Just below Embree's own limit on ray coordinates (1.844e18).
  static constexpr float kMaxRayReach = 1.8e18f;

  bool traceable(const Ray& ray) const;

  TriangleTest test_;
  float ray_reach_ = kMaxRayReach;
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* top_ = nullptr;
  std::vector<EmbreeMeshInput> meshes_;
  std::vector<RTCSceneTy*> mesh_scenes_;        ///< per mesh, made by its first instance (else null)
  std::vector<ClusteredMesh*> mesh_clusters_;  ///< per mesh with a scene
  std::vector<std::unique_ptr<ClusteredMesh>> clustered_;  ///< Embree holds pointers to them
  std::vector<Placement> objects_;              ///< per object id

  RTCSceneTy* mesh_scene(std::uint32_t mesh);
  /// Attaches `mesh`'s triangles to `scene` under `geom_id`; returns its clusters.
  ClusteredMesh* attach_triangles(RTCSceneTy* scene, const EmbreeMeshInput& mesh, unsigned geom_id,
                                  unsigned mask = ~0u);
  std::atomic<long long> memory_{0}, peak_{0};
  mutable std::mutex error_mutex_;
  std::string error_;

  static void on_error(void* self, int code, const char* message);
  static bool on_memory(void* self, std::ptrdiff_t bytes, bool post);
  void throw_if_error(const char* stage);
};

}  // namespace strata
