// Python view of strata::Session: construction (validation + BVH build), waiting and
// pixel copies run with the GIL released so Blender's UI and the add-on's polling
// loop stay responsive; everything else is a short call that keeps the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>

#include "bindings.h"
#include "render_pass_write.h"
#include "strata/render/session.h"

namespace strata::bindings {

namespace {

using namespace pybind11::literals;

/// Deletes a session with the GIL released: the destructor cancels and joins the
/// render threads, which may take a tile's time.
struct SessionDeleter {
  void operator()(Session* s) const noexcept {
    if (PyGILState_Check()) {
      py::gil_scoped_release release;
      delete s;
    } else {
      delete s;
    }
  }
};
using SessionHolder = std::unique_ptr<Session, SessionDeleter>;

Session* make_session(const SceneDesc& scene, const RenderSettings& settings,
                      const FilmDesc& film) {
  py::gil_scoped_release release;
  return new Session(scene, settings, film);
}

bool wait(Session& s, double timeout) {
  if (std::isnan(timeout) || timeout < 0) {
    throw py::value_error("Session.wait: timeout must be a number of seconds >= 0 (inf: until finished), got " +
                          std::to_string(timeout));
  }
  py::gil_scoped_release release;
  return s.wait(timeout);
}

py::array_t<float> read_pass(const Session& s, const std::string& name) {
  const FilmDesc& film = s.film();
  const int channels = s.pass_channels(name);
  py::array_t<float> out({static_cast<py::ssize_t>(film.height),
                          static_cast<py::ssize_t>(film.width),
                          static_cast<py::ssize_t>(channels)});
  float* dst = out.mutable_data();
  const auto count = static_cast<std::size_t>(out.size());
  {
    py::gil_scoped_release release;
    s.read_pass(name, dst, count);
  }
  return out;
}

bool write_pass(const Session& s, const std::string& name, std::uintptr_t pointer, int width,
                int height, int channels) {
  const FilmDesc& film = s.film();
  const int pass_channels = s.pass_channels(name);
  // A size disagreement between the caller and the session is a bug in the caller
  // (the slow path could not succeed either), unlike a header mismatch, which only
  // means the fast path does not apply.
  if (width != film.width || height != film.height || channels != pass_channels) {
    throw py::value_error("write_render_pass: pass '" + name + "' is " +
                          std::to_string(film.width) + " x " + std::to_string(film.height) +
                          " x " + std::to_string(pass_channels) + ", the caller expects " +
                          std::to_string(width) + " x " + std::to_string(height) + " x " +
                          std::to_string(channels));
  }
  py::gil_scoped_release release;
  return write_render_pass(s, name, pointer, width, height, channels);
}

std::string progress_repr(const Progress& p) {
  return "<strata.Progress samples " + std::to_string(p.samples_done) + "/" +
         std::to_string(p.samples_total) + " elapsed " + std::to_string(p.elapsed_seconds) +
         " s" + (p.finished ? " finished" : "") + (p.cancelled ? " cancelled" : "") + ">";
}

}  // namespace

void bind_session(py::module_& m) {
  py::class_<Progress>(m, "Progress", "A snapshot of a session's progress.")
      .def_readonly("samples_done", &Progress::samples_done)
      .def_readonly("samples_total", &Progress::samples_total)
      .def_readonly("fraction_done", &Progress::fraction_done)
      .def_readonly("elapsed_seconds", &Progress::elapsed_seconds)
      .def_readonly("rays_traced", &Progress::rays_traced)
      .def_readonly("memory_bytes", &Progress::memory_bytes)
      .def_readonly("peak_memory_bytes", &Progress::peak_memory_bytes)
      .def_readonly("bvh_memory_bytes", &Progress::bvh_memory_bytes)
      .def_readonly("relmse_estimate", &Progress::relmse_estimate)
      .def_readonly("finished", &Progress::finished)
      .def_readonly("cancelled", &Progress::cancelled)
      .def("as_dict",
           [](const Progress& p) {
             return py::dict("samples_done"_a = p.samples_done,
                             "samples_total"_a = p.samples_total,
                             "fraction_done"_a = p.fraction_done,
                             "elapsed_seconds"_a = p.elapsed_seconds,
                             "rays_traced"_a = p.rays_traced, "memory_bytes"_a = p.memory_bytes,
                             "peak_memory_bytes"_a = p.peak_memory_bytes,
                             "bvh_memory_bytes"_a = p.bvh_memory_bytes,
                             "relmse_estimate"_a = p.relmse_estimate,
                             "finished"_a = p.finished, "cancelled"_a = p.cancelled);
           })
      .def("__repr__", &progress_repr);

  py::class_<Session, SessionHolder>(m, "Session",
                                     "Validates and commits a scene, renders it in the "
                                     "background and hands out progress and pass pixels.")
      // No keep_alive: the core converts the description into its own render-time
      // data, so the add-on may drop a large SceneDesc once the session exists.
      .def(py::init(&make_session), "scene"_a, "settings"_a, "film"_a,
           "Validates the scene and builds the BVH (GIL released). Raises ValueError\n"
           "naming the object and the problem when the scene cannot be rendered.")
      .def("start", &Session::start, "Starts rendering in the background; returns at once.")
      .def("cancel", &Session::cancel, "Asks the render to stop; returns at once.")
      .def("wait", &wait, "timeout"_a,
           "Waits up to `timeout` seconds (GIL released; inf: until the render ends); True once\n"
           "the render finished. Any number of threads may wait at once.")
      .def("progress", &Session::progress)
      .def("warnings", &Session::warnings)
      .def("kernel", &Session::kernel,
           "The path tracer variant this render runs: the scene features and passes it is "
           "compiled for ('none' is the leanest).")
      .def(
          "mesh_defects",
          [](const Session& s) {
            py::list out;
            for (const MeshDefects& d : s.mesh_defects())
              out.append(py::dict("mesh"_a = d.mesh, "triangles"_a = d.triangles,
                                  "non_finite_triangles"_a = d.non_finite_triangles,
                                  "degenerate_triangles"_a = d.degenerate_triangles,
                                  "bad_normals"_a = d.bad_normals));
            return out;
          },
          "Meshes the commit repaired, as dicts: mesh (index), triangles (before), and how\n"
          "many were dropped for a non-finite vertex or zero area, and how many corner\n"
          "normals (zero length or not finite) were replaced by the face normal.")
      .def("pass_names", &Session::pass_names)
      .def("pass_channels", &Session::pass_channels, "name"_a)
      .def("read_pass", &read_pass, "name"_a,
           "A copy of the pass as float32 (height, width, channels), rows bottom-up.")
      .def("write_render_pass", &write_pass, "name"_a, "pointer"_a, "width"_a, "height"_a,
           "channels"_a,
           "Copies the pass into Blender 3.x's RenderPass at `pointer` (pass.as_pointer()).\n"
           "Returns False, writing nothing, if the struct's header does not match.")
      .def_property_readonly("film", [](const Session& s) { return s.film(); });
}

}  // namespace strata::bindings
