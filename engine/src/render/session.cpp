// The render loop: progressive rounds of samples over tiles on TBB, in a background
// thread, with cancellation and a time limit checked between tiles.
#include "strata/render/session.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <optional>
#include <mutex>
#include <sstream>
#include <thread>

#include "strata/core/error.h"
#include "strata/film/film.h"
#include "strata/film/pixel_filter.h"
#include "strata/film/sample_classes.h"
#include "strata/film/shadow_catcher.h"
#include "strata/integrator/kernel_variant.h"
#include "strata/integrator/path_tracer.h"
#include "strata/render/adaptive_schedule.h"
#include "strata/scene/render_scene.h"

namespace strata {

namespace {

using Clock = std::chrono::steady_clock;

/// The side of the square tiles a round is split into: 32 pixels, or smaller until
/// there are 128 per thread (down to 8). Each round ends when its last tile does, so
/// few tiles leave a thread idle at every round's end: on the 128 x 128 normal-map
/// bench scene (2 threads, 16 tiles of 32) 8-pixel tiles took 0.95x the time.
int tile_size(int width, int height, int threads) {
  int size = 32;
  const auto tiles = [&](int s) { return std::int64_t((width + s - 1) / s) * ((height + s - 1) / s); };
  while (size > 8 && tiles(size) < 128 * std::int64_t(threads)) size /= 2;
  return size;
}

/// The Color pass a Cycles-compatible Direct/Indirect pass is divided by, if any.
std::optional<PassType> color_of(PassType t) {
  switch (t) {
    case PassType::DiffuseDirect: case PassType::DiffuseIndirect: return PassType::DiffuseColor;
    case PassType::GlossyDirect: case PassType::GlossyIndirect: return PassType::GlossyColor;
    case PassType::TransmissionDirect: case PassType::TransmissionIndirect: return PassType::TransmissionColor;
    default: return std::nullopt;
  }
}

/// The film's own accumulators for a scene with a shadow catcher (film/shadow_catcher.h).
constexpr std::array<PassType, 4> kCatcherAccumulators{PassType::CatcherMatte, PassType::CatcherLight,
                                                       PassType::CatcherSamples, PassType::CatcherBackdrop};

/// The requested passes, then hidden Color accumulators that requested Direct /
/// Indirect passes divide by when their Color pass itself was not requested, then the
/// shadow catcher's accumulators when the scene has a catcher.
std::vector<PassRequest> expand_passes(const RenderSettings& s, bool has_shadow_catcher) {
  std::vector<PassRequest> all = s.passes;
  if (has_shadow_catcher)
    for (const PassType t : kCatcherAccumulators) all.push_back({"__Catcher" + std::to_string(int(t)), t, ""});
  for (const PassRequest& p : s.passes) {
    const auto color = color_of(p.type);
    if (!color) continue;
    const bool present = std::any_of(all.begin(), all.end(), [&](const PassRequest& q) { return q.type == *color; });
    if (!present) all.push_back({"__" + std::string(blender_pass_name(*color)), *color, ""});
  }
  return all;
}

std::vector<PassSpec> film_passes(const RenderSettings& s, bool has_shadow_catcher) {
  const std::vector<PassRequest> all = expand_passes(s, has_shadow_catcher);
  std::vector<PassSpec> passes{{"Combined", 4}};
  for (std::size_t k = 0; k < all.size(); ++k) {
    const PassRequest& p = all[k];
    if (p.name.empty()) throw Error("passes: a pass needs a name");
    if (k < s.passes.size() && p.name.starts_with("__"))
      throw Error("pass '" + p.name + "': names starting with '__' are reserved for Strata's own accumulators");
    for (const PassSpec& q : passes)
      if (q.name == p.name) throw Error("pass '" + p.name + "': the name is used twice");
    PassSpec spec{p.name, pass_channels(p.type), pass_is_first_sample_only(p.type)};
    spec.hidden = k >= s.passes.size();
    if (const auto color = color_of(p.type))
      for (std::size_t j = 0; j < all.size(); ++j)
        if (all[j].type == *color) spec.divide_by = int(j) + 1;  // film index: Combined is 0
    passes.push_back(spec);
  }
  return passes;
}

/// The automaton of the path-class passes, rule i = the i-th PathClass request.
std::unique_ptr<LpeAutomaton> compile_path_passes(const RenderSettings& s) {
  std::vector<std::string> expressions;
  for (const PassRequest& p : s.passes) {
    if (p.type != PassType::PathClass) continue;
    try {
      LpeAutomaton({p.expression});  // compiled alone first, so an error names its pass
    } catch (const std::bad_alloc&) {
      throw Error("pass '" + p.name + "': its light path expression needs more memory than there is; simplify it");
    } catch (const std::exception& e) {  // a syntax error, or beyond the automaton's limits
      throw Error("pass '" + p.name + "': " + e.what());
    }
    expressions.push_back(p.expression);
  }
  if (expressions.empty()) return nullptr;
  if (expressions.size() > LpeAutomaton::kMaxRules)
    throw Error("passes: at most " + std::to_string(LpeAutomaton::kMaxRules) + " path-class passes per render");
  try {
    return std::make_unique<LpeAutomaton>(expressions);
  } catch (const std::bad_alloc&) {
    throw Error("passes: the path-class passes' expressions together need more memory than there is");
  } catch (const LpeError& e) {  // each compiled alone above: only the limits of the whole remain
    throw Error(std::string("passes: ") + e.what());
  }
}

/// Where a film pass (after Combined) takes its per-sample value from.
struct PassSource {
  PassType type;
  int index;  ///< PathClass: rule; Cycles light passes: CyclesLight entry
};

std::vector<PassSource> pass_sources(const RenderSettings& s, bool has_shadow_catcher) {
  std::vector<PassSource> out;
  int rule = 0;
  for (const PassRequest& p : expand_passes(s, has_shadow_catcher)) {
    int index = 0;
    switch (p.type) {
      case PassType::PathClass: index = rule++; break;
      case PassType::DiffuseDirect: index = kDiffuseDirect; break;
      case PassType::DiffuseIndirect: index = kDiffuseIndirect; break;
      case PassType::GlossyDirect: index = kGlossyDirect; break;
      case PassType::GlossyIndirect: index = kGlossyIndirect; break;
      case PassType::TransmissionDirect: index = kTransmissionDirect; break;
      case PassType::TransmissionIndirect: index = kTransmissionIndirect; break;
      case PassType::Emission: index = kEmit; break;
      case PassType::Environment: index = kEnvironment; break;
      default: break;
    }
    out.push_back({p.type, index});
  }
  return out;
}

bool is_cycles_light_pass(PassType t) {
  switch (t) {
    case PassType::DiffuseDirect: case PassType::DiffuseIndirect: case PassType::GlossyDirect:
    case PassType::GlossyIndirect: case PassType::TransmissionDirect: case PassType::TransmissionIndirect:
    case PassType::Emission: case PassType::Environment:
      return true;
    default:
      return false;
  }
}

/// Which of the camera ray's first-hit values the requested passes read.
struct FirstHitNeeds {
  bool colors = false;  ///< Diffuse / Glossy / Transmission Color, Denoising Albedo
  bool normal = false;  ///< Normal, Denoising Normal
  bool uv = false;
  bool single = false;  ///< Depth, Object / Material Index: sample 0's value
  bool any() const { return colors || normal || uv || single; }

  static FirstHitNeeds of(const std::vector<PassSource>& sources) {
    FirstHitNeeds n;
    for (const PassSource& src : sources) switch (src.type) {
        case PassType::DiffuseColor: case PassType::GlossyColor: case PassType::TransmissionColor:
        case PassType::DenoisingAlbedo:
          n.colors = true;
          break;
        case PassType::Normal: case PassType::DenoisingNormal: n.normal = true; break;
        case PassType::UV: n.uv = true; break;
        case PassType::Depth: case PassType::ObjectIndex: case PassType::MaterialIndex: n.single = true; break;
        // No default: a new pass type must say here whether it reads the first hit.
        case PassType::PathClass: case PassType::DiffuseDirect: case PassType::DiffuseIndirect:
        case PassType::GlossyDirect: case PassType::GlossyIndirect: case PassType::TransmissionDirect:
        case PassType::TransmissionIndirect: case PassType::Emission: case PassType::Environment:
        case PassType::ShadowCatcher: case PassType::CatcherMatte: case PassType::CatcherLight:
        case PassType::CatcherSamples: case PassType::CatcherBackdrop:
          break;
      }
    return n;
  }
};

/// A pixel's sums over one round's samples of what the kernel returns besides
/// Combined. The passes are read from them once per pixel (pass_value): a switch per
/// pass and sample took 7 % of normalmap.blend's render time with Cycles' 11 light
/// passes.
struct PixelSums {
  using Sum = std::array<double, 3>;
  std::array<Sum, kCyclesLightCount> light;
  Sum diffuse_color, glossy_color, transmission_color, normal, uv;
  std::array<Sum, LpeAutomaton::kMaxRules> classes;
  FirstHit first_sample;  ///< sample 0's, for the passes that hold one sample's value
  bool has_first_sample = false;
  // Shadow catcher scenes (film/shadow_catcher.h).
  Sum matte, catcher, backdrop;
  double matte_alpha = 0, caught = 0;

  static void add(Sum& sum, const Vec3& v) {
    sum[0] += v.x;
    sum[1] += v.y;
    sum[2] += v.z;
  }
  /// Zeroes what a pixel's round sums into (only the classes in use).
  void clear(std::size_t class_count) {
    light = {};
    diffuse_color = glossy_color = transmission_color = normal = uv = Sum{};
    std::fill_n(classes.begin(), class_count, Sum{});
    has_first_sample = false;
    matte = catcher = backdrop = Sum{};
    matte_alpha = caught = 0;
  }
  void add_catcher(const CatcherResult& c) {
    add(matte, c.matte);
    matte_alpha += c.matte_alpha;
    add(catcher, c.catcher);
    caught += c.caught ? 1.0 : 0.0;
    add(backdrop, c.backdrop);
  }
  /// Adds one sample: its light by Cycles' classes (the ones it added to: the others
  /// are zero), the parts of its first hit that `needs` names, and its path classes.
  void add_sample(const PathResult& r, std::span<const Rgb> classes_of_sample, const FirstHitNeeds& needs,
                  bool sample_zero) {
    for (std::uint32_t m = r.light_added; m; m &= m - 1) {
      const int k = std::countr_zero(m);
      add(light[std::size_t(k)], r.light[std::size_t(k)]);
    }
    const FirstHit& f = r.first;
    if (needs.colors) {
      add(diffuse_color, f.diffuse_color);
      add(glossy_color, f.glossy_color);
      add(transmission_color, f.transmission_color);
    }
    if (needs.normal) add(normal, f.normal);
    if (needs.uv) add(uv, Vec3{f.u, f.v, f.uv_valid});
    if (sample_zero && needs.any()) first_sample = f, has_first_sample = true;
    for (std::size_t c = 0; c < classes_of_sample.size(); ++c) add(classes[c], classes_of_sample[c]);
  }
};

/// The largest |value| one sample may add to a pass: 2^32 samples of it still sum
/// within float's range, so no pass ever holds an infinity (or a NaN made from one).
constexpr float kMaxSampleValue = 1e25f;

bool in_film_range(const Vec3& v) {  // false for NaN
  return std::abs(v.x) <= kMaxSampleValue && std::abs(v.y) <= kMaxSampleValue && std::abs(v.z) <= kMaxSampleValue;
}

/// Whether every value a sample adds to the film is finite and in range. A sample
/// that is not is dropped from every pass, so that the passes still sum to Combined.
bool sample_in_film_range(const PathResult& r, std::span<const Rgb> classes) {
  if (!in_film_range(r.radiance)) return false;
  for (std::uint32_t m = r.light_added; m; m &= m - 1)
    if (!in_film_range(r.light[std::size_t(std::countr_zero(m))])) return false;
  for (const Rgb& c : classes)
    if (!in_film_range(c)) return false;
  const CatcherResult& c = r.catcher;
  if (!in_film_range(c.matte) || !in_film_range(c.catcher) || !in_film_range(c.backdrop)) return false;
  const FirstHit& f = r.first;
  return in_film_range(f.diffuse_color) && in_film_range(f.glossy_color) && in_film_range(f.transmission_color) &&
         in_film_range(f.normal) && std::isfinite(f.depth) && std::isfinite(f.u) && std::isfinite(f.v);
}

/// Writes a pass's sum over a pixel's round (after Combined) into `dst`.
void pass_value(const PassSource& src, const PixelSums& p, double* dst) {
  const auto put = [dst](const PixelSums::Sum& v) { std::copy(v.begin(), v.end(), dst); };
  switch (src.type) {
    case PassType::PathClass: put(p.classes[std::size_t(src.index)]); break;
    case PassType::DiffuseColor: put(p.diffuse_color); break;
    case PassType::GlossyColor: put(p.glossy_color); break;
    case PassType::TransmissionColor: put(p.transmission_color); break;
    case PassType::Normal: case PassType::DenoisingNormal: put(p.normal); break;
    case PassType::DenoisingAlbedo:
      for (int c = 0; c < 3; ++c) dst[c] = p.diffuse_color[c] + p.glossy_color[c] + p.transmission_color[c];
      break;
    case PassType::UV: put(p.uv); break;
    case PassType::Depth: dst[0] = p.has_first_sample ? p.first_sample.depth : 0.0; break;
    case PassType::ObjectIndex: dst[0] = p.has_first_sample ? p.first_sample.object_index : 0.0; break;
    case PassType::MaterialIndex: dst[0] = p.has_first_sample ? p.first_sample.material_index : 0.0; break;
    case PassType::ShadowCatcher: put(PixelSums::Sum{}); break;  // composed when read
    case PassType::CatcherMatte: put(p.matte), dst[3] = p.matte_alpha; break;
    case PassType::CatcherLight: put(p.catcher); break;
    case PassType::CatcherSamples: dst[0] = p.caught; break;
    case PassType::CatcherBackdrop: put(p.backdrop); break;
    default: put(p.light[std::size_t(src.index)]); break;  // Cycles-compatible light passes
  }
}

void validate(const RenderSettings& s, const FilmDesc& f) {
  if (s.samples < 1) throw Error("render settings: samples must be at least 1");
  if (s.max_bounces < 0 || s.diffuse_bounces < 0 || s.glossy_bounces < 0 || s.transmission_bounces < 0)
    throw Error("render settings: bounce limits must not be negative");
  if (s.transparent_max_bounces < 0) throw Error("render settings: transparent bounces must not be negative");
  if (s.threads < 0 || s.threads > kMaxThreads)
    throw Error("render settings: threads must be in [0, " + std::to_string(kMaxThreads) + "] (0: all cores)");
  if (!(s.time_limit >= 0)) throw Error("render settings: the time limit must not be negative");
  if (s.use_adaptive_sampling && !(s.adaptive_threshold >= 0))
    throw Error("render settings: the adaptive threshold must not be negative (0: automatic)");
  if (f.full_width <= 0 || f.full_height <= 0) throw Error("film: the image size must be positive");
  if (f.width <= 0 || f.height <= 0) throw Error("film: the render region is empty");
  if (f.x0 < 0 || f.y0 < 0 || std::int64_t(f.x0) + f.width > f.full_width ||
      std::int64_t(f.y0) + f.height > f.full_height)
    throw Error("film: the render region lies outside the image");
}


}  // namespace

struct Session::Impl {
  std::size_t desc_bytes;  ///< the SceneDesc this session was built from (see Progress)
  RenderSettings settings;
  FilmDesc film_desc;
  std::vector<std::string> warnings;
  std::unique_ptr<RenderScene> scene;
  PixelFilter filter;
  Film film;
  std::unique_ptr<LpeAutomaton> classifier;  ///< null when no path pass is requested
  std::vector<PassSource> sources;           ///< film pass k + 1 comes from sources[k]
  bool split_light = false;                  ///< a Cycles-compatible light pass is requested
  CatcherCombined catcher_combined = CatcherCombined::ShadowInAlpha;  ///< shadow catcher scenes
  FirstHitNeeds first_hit;                   ///< what data and Color passes read of the camera ray's first hit
  unsigned kernel_variant = 0;               ///< integrator/kernel_variant.h

  std::thread worker;
  std::atomic<bool> cancel_requested{false};
  std::atomic<std::uint32_t> samples_done{0};
  std::atomic<std::uint64_t> pixel_samples_done{0};
  std::atomic<std::uint64_t> rays{0};
  std::atomic<std::uint64_t> dropped_samples{0};
  std::atomic<double> relmse_estimate{std::numeric_limits<double>::quiet_NaN()};
  std::vector<std::uint8_t> active;  ///< adaptive sampling: pixels still sampled (region order)
  int tile_side = 32;                 ///< in pixels (tile_size)

  mutable std::mutex mutex;
  std::condition_variable finished_cv;
  bool started = false, finished = false, cancelled = false;
  std::string error;
  Clock::time_point start_time;
  double end_seconds = 0;

  Impl(const SceneDesc& desc, const RenderSettings& s, const FilmDesc& f)
      : desc_bytes(memory_bytes(desc)),
        settings(s),
        film_desc((validate(s, f), f)),
        scene(std::make_unique<RenderScene>(desc, f, s, warnings)),
        filter(s.filter, s.filter == FilterType::Box ? std::max(s.filter_width, 1e-3f) : s.filter_width),
        film(f, film_passes(s, scene->features().has_shadow_catcher), s.use_adaptive_sampling),
        classifier(compile_path_passes(s)),
        sources(pass_sources(s, scene->features().has_shadow_catcher)) {
    for (const PassRequest& p : s.passes) split_light |= is_cycles_light_pass(p.type);
    // Cycles composes Combined as the matte when the Shadow Catcher pass is asked for.
    const bool catcher_pass = std::any_of(s.passes.begin(), s.passes.end(),
                                          [](const PassRequest& p) { return p.type == PassType::ShadowCatcher; });
    catcher_combined = catcher_pass        ? CatcherCombined::Matte
                       : s.film_transparent ? CatcherCombined::ShadowInAlpha
                                            : CatcherCombined::OverBackdrop;
    first_hit = FirstHitNeeds::of(sources);
    kernel_variant = strata::kernel_variant(scene->features(), classifier && classifier->rule_count() > 0,
                                            split_light, first_hit.any(), s.general_kernel);
  }

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_time).count(); }
  bool should_stop() const {
    return cancel_requested.load(std::memory_order_relaxed) ||
           (settings.time_limit > 0 && elapsed() >= settings.time_limit);
  }

  void render_tile(const PathTracer& tracer, TileBuffer& tile, int tx, int ty, std::uint32_t s0, std::uint32_t s1) {
    const int w = std::min(tile_side, film_desc.width - tx), h = std::min(tile_side, film_desc.height - ty);
    // Without adaptive sampling every pixel's every pass value is written below.
    tile.reset(tx, ty, w, h, film.passes(), settings.use_adaptive_sampling, !settings.use_adaptive_sampling);
    std::uint64_t tile_rays = 0, dropped = 0;
    std::vector<double>& combined = tile.passes[0];
    const std::size_t class_count = classifier ? classifier->rule_count() : 0;
    const bool has_catcher = scene->features().has_shadow_catcher;
    // Adaptive sampling: skip the tile when none of its pixels is still active.
    if (settings.use_adaptive_sampling) {
      bool any = false;
      for (int y = 0; y < h && !any; ++y)
        for (int x = 0; x < w && !any; ++x) any = active[std::size_t(ty + y) * film_desc.width + tx + x] != 0;
      if (!any) {
        pixel_samples_done += std::uint64_t(w) * h * (s1 - s0);
        return;
      }
    }
    std::array<Rgb, LpeAutomaton::kMaxRules> classes;
    const bool pinhole = !scene->camera().has_lens();
    // A pixel's passes are summed here over its samples, then stored once: the tile's
    // pass buffers are a cache line apiece per pixel and pass.
    PixelSums pixel_sums;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        // Full-frame pixel coordinates: a region renders the same pixels as a full frame.
        const int px = film_desc.x0 + tx + x, py = film_desc.y0 + ty + y;
        if (settings.use_adaptive_sampling && !active[std::size_t(ty + y) * film_desc.width + tx + x]) continue;
        double sum[4] = {0, 0, 0, 0}, class_one[3] = {0, 0, 0};
        pixel_sums.clear(class_count);
        for (std::uint32_t s = s0; s < s1; ++s) {
          SampleStream rng(settings.sampler, std::uint32_t(px), std::uint32_t(py), s, settings.seed);
          const Point2 u_filter = rng.next_2d();
          Point2 u_lens{0.5f, 0.5f};
          if (pinhole)
            rng.skip_2d();
          else
            u_lens = rng.next_2d();
          const Point2 offset = filter.sample(u_filter.x, u_filter.y);
          const Ray ray = scene->camera().generate_ray(float(px) + 0.5f + offset.x, float(py) + 0.5f + offset.y,
                                                       u_lens.x, u_lens.y);
          std::fill_n(classes.begin(), class_count, Rgb(0.0f));
          PathResult r = tracer.trace(ray, rng, tile_rays, std::span(classes.data(), class_count));
          if (!sample_in_film_range(r, std::span<const Rgb>(classes.data(), class_count))) {
            ++dropped;  // never let one bad path poison a pixel: drop its light everywhere
            r.radiance = Rgb(0.0f);
            r.light.fill(Rgb(0.0f));
            r.light_added = 0;
            r.first = FirstHit{};
            r.catcher = CatcherResult{};
            std::fill_n(classes.begin(), class_count, Rgb(0.0f));
          }
          if (has_catcher) pixel_sums.add_catcher(r.catcher);
          const Rgb radiance = r.radiance;
          pixel_sums.add_sample(r, std::span<const Rgb>(classes.data(), class_count), first_hit,
                                s == 0);
          sum[0] += radiance.x;
          sum[1] += radiance.y;
          sum[2] += radiance.z;
          sum[3] += r.alpha;
          if (settings.use_adaptive_sampling && sample_class(s)) {
            class_one[0] += radiance.x;
            class_one[1] += radiance.y;
            class_one[2] += radiance.z;
          }
        }
        const std::size_t i = std::size_t(y) * w + x;
        for (std::size_t k = 0; k < sources.size(); ++k)
          pass_value(sources[k], pixel_sums, tile.passes[k + 1].data() + std::size_t(film.passes()[k + 1].channels) * i);
        for (int c = 0; c < 4; ++c) combined[4 * i + c] = sum[c];
        if (settings.use_adaptive_sampling)
          for (int c = 0; c < 3; ++c) tile.class_one[3 * i + c] = class_one[c];
        tile.counts[i] = s1 - s0;
      }
    }
    film.merge(tile);
    rays += tile_rays;
    dropped_samples += dropped;
    pixel_samples_done += std::uint64_t(w) * h * (s1 - s0);
  }

  void run() {
    const PathTracer tracer(*scene, settings, classifier.get(), kernel_variant);
    tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
    tile_side = tile_size(film_desc.width, film_desc.height, arena.max_concurrency());
    const int tiles_x = (film_desc.width + tile_side - 1) / tile_side;
    const int tiles_y = (film_desc.height + tile_side - 1) / tile_side;
    const int tile_count = tiles_x * tiles_y;
    tbb::enumerable_thread_specific<TileBuffer> buffers;

    // The first live estimate after a second: a shorter render only needs the final one
    // (2-3 ms at 128^2, on one thread).
    double next_estimate_at = 1.0;
    const AdaptiveSchedule adaptive(settings.adaptive_threshold, settings.adaptive_min_samples, settings.samples);
    if (settings.use_adaptive_sampling) active.assign(std::size_t(film_desc.width) * film_desc.height, 1);
    std::uint32_t s0 = 0;
    while (s0 < settings.samples && !should_stop()) {
      // Small first rounds give a quick first image; every adaptive checkpoint ends one.
      const std::uint32_t s1 = AdaptiveSchedule::round_end(s0, settings.samples);
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const tbb::blocked_range<int>& range) {
          for (int t = range.begin(); t < range.end(); ++t) {
            if (should_stop()) return;
            render_tile(tracer, buffers.local(), (t % tiles_x) * tile_side, (t / tiles_x) * tile_side, s0, s1);
          }
        });
      });
      if (should_stop()) break;
      // The live estimate is for the status line: refreshed at most once a second and
      // never for more than 2 % of the time, since it runs on one thread between rounds.
      if (elapsed() >= next_estimate_at) {
        const double t0 = elapsed();
        relmse_estimate = film.estimate_relmse();
        const double t1 = elapsed();
        if (std::isfinite(relmse_estimate.load())) next_estimate_at = t1 + std::max(1.0, 50.0 * (t1 - t0));
      }
      samples_done = s1;
      s0 = s1;
      // Between rounds only: the decision depends on the image, never on timing.
      if (settings.use_adaptive_sampling && adaptive.check_after(s1) &&
          film.update_active_pixels(adaptive.error_limit(), active) == 0)
        break;
    }
    relmse_estimate = film.estimate_relmse();  // the final one, also after a cancelled or timed-out round
    if (dropped_samples > 0) {
      std::lock_guard lock(mutex);
      warnings.push_back(std::to_string(dropped_samples.load()) +
                         " samples gave a non-finite or out-of-range value and were dropped");
    }
  }

  /// The film index of the first pass of `type` (-1: none).
  int film_index_of(PassType type) const {
    for (std::size_t k = 0; k < sources.size(); ++k)
      if (sources[k].type == type) return int(k) + 1;
    return -1;
  }
  /// Whether the path-class pass at film index `index` holds the light of the path
  /// "C B" (the world seen directly), which gets the world behind a catcher.
  bool sees_backdrop(int index) const {
    const PassSource& src = sources[std::size_t(index - 1)];
    if (src.type != PassType::PathClass || !classifier) return false;
    const RuleMask m = classifier->accepted(classifier->advance(classifier->start(), kSymbolBackground));
    return (m >> src.index) & 1u;
  }
  /// Whether film pass `index` is read composed from the shadow catcher's accumulators.
  bool composed(int index) const {
    const bool catcher_pass = index > 0 && sources[std::size_t(index - 1)].type == PassType::ShadowCatcher;
    if (!scene->features().has_shadow_catcher) return catcher_pass;
    return index == 0 || catcher_pass || (catcher_combined == CatcherCombined::OverBackdrop && sees_backdrop(index));
  }
  std::vector<float> read_all(int index) const {
    const std::size_t pixels = std::size_t(film_desc.width) * film_desc.height;
    std::vector<float> v(pixels * std::size_t(film.passes()[std::size_t(index)].channels));
    film.read(index, v.data(), v.size());
    return v;
  }
  /// Combined, the Shadow Catcher pass, or a path-class pass that sees the world,
  /// composed as Cycles' film composes them (film/shadow_catcher.h).
  void read_composed(int index, float* dst, std::size_t float_count) const {
    const std::size_t pixels = std::size_t(film_desc.width) * film_desc.height;
    const int channels = film.passes()[std::size_t(index)].channels;
    if (float_count != pixels * std::size_t(channels))
      throw Error("film: pass '" + film.passes()[std::size_t(index)].name + "' needs " +
                  std::to_string(pixels * std::size_t(channels)) + " floats, the destination holds " +
                  std::to_string(float_count));
    if (!scene->features().has_shadow_catcher) {  // the Shadow Catcher pass without catchers: no shadow
      std::fill_n(dst, float_count, 1.0f);
      return;
    }
    const std::vector<float> combined = read_all(0), matte = read_all(film_index_of(PassType::CatcherMatte)),
                             light = read_all(film_index_of(PassType::CatcherLight)),
                             caught = read_all(film_index_of(PassType::CatcherSamples)),
                             backdrop = read_all(film_index_of(PassType::CatcherBackdrop));
    const std::vector<float> own = index == 0 ? std::vector<float>{} : read_all(index);
    const auto rgb = [](const std::vector<float>& v, std::size_t i, int stride) {
      return Rgb(v[i * stride], v[i * stride + 1], v[i * stride + 2]);
    };
    for (std::size_t i = 0; i < pixels; ++i) {
      const CatcherPixel p{rgb(combined, i, 4), combined[4 * i + 3], rgb(matte, i, 4), matte[4 * i + 3],
                           rgb(light, i, 3),    caught[i],           rgb(backdrop, i, 3)};
      float* out = dst + i * std::size_t(channels);
      if (index == 0) {
        const CatcherComposite c = composite_combined(p, catcher_combined);
        out[0] = c.rgb.x, out[1] = c.rgb.y, out[2] = c.rgb.z, out[3] = c.alpha;
      } else if (sources[std::size_t(index - 1)].type == PassType::ShadowCatcher) {
        const Rgb f = shadow_catcher_factor(p);
        out[0] = f.x, out[1] = f.y, out[2] = f.z;
      } else {  // a path class with the world seen directly: the world behind the catcher too
        const Rgb behind = composite_combined(p, catcher_combined).backdrop_added;
        for (int c = 0; c < 3; ++c) out[c] = own[i * 3 + std::size_t(c)] + behind[c];
      }
    }
  }
};

namespace {

/// What an allocation failure while setting a session up means to a user: how much the
/// film alone takes (the likeliest cause at huge resolutions).
std::string out_of_memory_message(const RenderSettings& settings, const FilmDesc& film) {
  std::size_t floats_per_pixel = 0;
  for (const PassSpec& p : film_passes(settings, false)) floats_per_pixel += std::size_t(p.channels);
  const double film_bytes = double(film.width) * film.height * (floats_per_pixel * sizeof(float) + sizeof(std::uint32_t));
  std::ostringstream m;
  m.precision(3);
  m << "not enough memory for this render: its " << film.width << " x " << film.height << " film with "
    << floats_per_pixel << " values per pixel alone needs " << film_bytes / double(1u << 30)
    << " GiB; lower the resolution or the number of passes, or simplify the scene";
  return m.str();
}

}  // namespace

Session::Session(const SceneDesc& scene, const RenderSettings& settings, const FilmDesc& film) try
    : impl_(std::make_unique<Impl>(scene, settings, film)) {
} catch (const std::bad_alloc&) {
  throw Error(out_of_memory_message(settings, film));
}

Session::~Session() {
  cancel();
  if (impl_->worker.joinable()) impl_->worker.join();
}

void Session::start() {
  Impl& s = *impl_;
  {
    std::lock_guard lock(s.mutex);
    if (s.started) return;
    s.started = true;
    s.start_time = Clock::now();
  }
  s.worker = std::thread([&s] {
    std::string error;
    try {
      s.run();
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown error on a render thread";
    }
    std::lock_guard lock(s.mutex);
    s.error = error;
    s.cancelled = s.cancel_requested.load();
    s.finished = true;
    s.end_seconds = s.elapsed();
    s.finished_cv.notify_all();
  });
}

void Session::cancel() { impl_->cancel_requested = true; }

bool Session::wait(double timeout_seconds) {
  Impl& s = *impl_;
  std::unique_lock lock(s.mutex);
  if (!s.started) throw Error("session: wait() before start()");
  // Waited for in slices of at most an hour: a longer (or infinite) timeout would
  // overflow the clock's count. Only the destructor joins the worker, so any number
  // of threads may wait at once; `finished` is set under the mutex after the render.
  constexpr double kSliceSeconds = 3600;
  double remaining = std::isnan(timeout_seconds) ? 0.0 : std::max(0.0, timeout_seconds);
  while (!s.finished && remaining > 0) {
    const double slice = std::min(remaining, kSliceSeconds);
    s.finished_cv.wait_for(lock, std::chrono::duration<double>(slice), [&] { return s.finished; });
    remaining -= slice;
  }
  if (!s.finished) return false;
  if (!s.error.empty()) throw Error(s.error);
  return true;
}

Progress Session::progress() const {
  const Impl& s = *impl_;
  Progress p;
  p.samples_total = s.settings.samples;
  p.samples_done = s.samples_done.load();
  const double total = double(s.settings.samples) * s.film_desc.width * s.film_desc.height;
  p.fraction_done = std::min(1.0, double(s.pixel_samples_done.load()) / total);
  p.rays_traced = s.rays.load();
  p.relmse_estimate = s.relmse_estimate.load();
  p.memory_bytes = s.scene->memory_bytes() + s.film.memory_bytes();
  p.bvh_memory_bytes = s.scene->bvh_memory_bytes();
  p.peak_memory_bytes = s.desc_bytes + s.scene->peak_memory_bytes() + s.film.memory_bytes();
  std::lock_guard lock(s.mutex);
  p.finished = s.finished;
  p.cancelled = s.cancelled;
  p.elapsed_seconds = s.finished ? s.end_seconds : (s.started ? s.elapsed() : 0.0);
  return p;
}

std::vector<MeshDefects> Session::mesh_defects() const { return impl_->scene->mesh_defects(); }

std::vector<std::string> Session::warnings() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->warnings;
}

std::string Session::kernel() const { return kernel_variant_name(impl_->kernel_variant); }

std::vector<std::string> Session::pass_names() const {
  std::vector<std::string> names;
  for (const PassSpec& p : impl_->film.passes())
    if (!p.hidden) names.push_back(p.name);
  return names;
}

int Session::pass_channels(const std::string& name) const {
  const int i = impl_->film.pass_index(name);
  if (i < 0 || impl_->film.passes()[i].hidden) throw Error("session: no pass named '" + name + "'");
  return impl_->film.passes()[i].channels;
}

void Session::read_pass(const std::string& name, float* dst, std::size_t float_count) const {
  const int i = impl_->film.pass_index(name);
  if (i < 0 || impl_->film.passes()[i].hidden) throw Error("session: no pass named '" + name + "'");
  if (impl_->composed(i))
    impl_->read_composed(i, dst, float_count);
  else
    impl_->film.read(i, dst, float_count);
}

const FilmDesc& Session::film() const { return impl_->film_desc; }

}  // namespace strata
