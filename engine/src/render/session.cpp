// The render loop: progressive rounds of samples over tiles on TBB, in a background
// thread, with cancellation and a time limit checked between tiles. What the film's
// passes are and how they are filled and read is the pass plumbing's
// (render/pass_layout.h, pixel_sums.h, composed_passes.h).
#include "strata/render/session.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "render/composed_passes.h"
#include "render/pass_layout.h"
#include "render/pixel_sums.h"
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
/// few tiles leave a thread idle at every round's end.
int tile_size(int width, int height, int threads) {
  int size = 32;
  const auto tiles = [&](int s) { return std::int64_t((width + s - 1) / s) * ((height + s - 1) / s); };
  while (size > 8 && tiles(size) < 128 * std::int64_t(threads)) size /= 2;
  return size;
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

    // The first live estimate after a second: a shorter render only needs the final one.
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

  /// The shadow catcher's composed reads of this film.
  ComposedPasses composed_passes() const {
    return {film, sources, classifier.get(), scene->features().has_shadow_catcher, catcher_combined};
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
  if (const ComposedPasses composed = impl_->composed_passes(); composed.composed(i))
    composed.read(i, dst, float_count);
  else
    impl_->film.read(i, dst, float_count);
}

const FilmDesc& Session::film() const { return impl_->film_desc; }

}  // namespace strata
